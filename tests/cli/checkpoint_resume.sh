#!/usr/bin/env bash
# Issue 7 items 1, 2 and 7 (checkpoint and restart): a UCT killed with
# SIGKILL at a random step and resumed with `mpsoil uct --resume` gives
# results bitwise identical to an uninterrupted run — uct.csv, the summary
# (less its wall time), the PVD and every frame; the same for `mpsoil run`
# (log.csv less its timing columns). SIGTERM writes a checkpoint and exits
# 143; a changed scenario is refused with the difference named; a damaged
# newest checkpoint falls back to the one before; a checkpoint that cannot
# be written (a rename that fails, and a full disk where tmpfs can be mounted)
# stops the run with a clear error and leaves the last good checkpoint; a
# read-only output folder is a clear error too.
set -uo pipefail
bin=$1; src=$2
tmp=$(mktemp -d)
cleanup() {
  for m in full readonly; do mountpoint -q "$tmp/$m" 2>/dev/null && umount "$tmp/$m"; done
  rm -rf "$tmp"
}
trap cleanup EXIT
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }
strip() { grep -v '"wall_time_s"' "$1"; }
same_uct() {  # same_uct A B: every result of two UCT folders is identical
  cmp "$1/uct.csv" "$2/uct.csv" || fail "$2: uct.csv differs from the uninterrupted run"
  diff <(strip "$1/summary.json") <(strip "$2/summary.json") >/dev/null || fail "$2: summary.json differs"
  cmp "$1/particles.pvd" "$2/particles.pvd" || fail "$2: particles.pvd differs"
  for f in "$1"/frames/*.vtu; do cmp "$f" "$2/frames/$(basename "$f")" || fail "$2: frame $(basename "$f") differs"; done
  [[ $(ls "$1/frames" | wc -l) == $(ls "$2/frames" | wc -l) ]] || fail "$2: another number of frame files"
  [[ ! -e $2/checkpoints ]] || fail "$2: a finished run kept its checkpoints"
}
rows() { [[ -f $1 ]] && wc -l <"$1" || echo 0; }
# kill_at SIGNAL ROWS FILE -- command: starts the command, sends SIGNAL once FILE has ROWS lines.
kill_at() {
  local sig=$1 n=$2 file=$3; shift 4
  "$@" >/dev/null 2>&1 &
  local pid=$!
  while kill -0 "$pid" 2>/dev/null && (( $(rows "$file") < n )); do sleep 0.02; done
  kill "-$sig" "$pid" 2>/dev/null
  wait "$pid"
}

uct=(--set uct.particle_spacing=5mm --set uct.duration=90s --threads 2 --quiet)
"$bin" uct "${uct[@]}" --out ref >/dev/null || fail "the reference UCT failed"
steps=$(( $(rows ref/uct.csv) - 2 ))

# 1. SIGKILL at a random step (reported, so a failure can be replayed).
# From 11 rows (9 steps): the checkpoints of steps 4 and 8 are both on disk
# by then (a kill at 6 rows found none yet, and the test expects two); well
# before the end: a fast machine must not finish first.
at=$(( 11 + RANDOM % (steps / 2 - 6) ))
echo "SIGKILL after $at rows of $steps steps"
kill_at KILL "$at" killed/uct.csv -- "$bin" uct "${uct[@]}" --out killed --checkpoint-steps 4
(( $(ls killed/checkpoints | wc -l) == 2 )) || fail "expected the last 2 checkpoints: $(ls killed/checkpoints)"
[[ ! -e killed/summary.json ]] || fail "a killed run wrote a summary"
"$bin" uct --resume killed --quiet >/dev/null || fail "resume after SIGKILL failed"
same_uct ref killed
grep -q '"resumed"' killed/run.json || fail "run.json does not note the resumption"

# 2. SIGTERM: a checkpoint at once, exit 143, then resume; a thread count change is allowed.
kill_at TERM 20 term/uct.csv -- "$bin" uct "${uct[@]}" --out term
rc=$?; [[ $rc == 143 ]] || fail "SIGTERM: exit $rc, expected 143"
ls term/checkpoints/*.ckpt >/dev/null 2>&1 || fail "SIGTERM wrote no checkpoint"
out=$("$bin" uct --resume term --set uct.plastic_viscosity=20000 2>&1); rc=$?
[[ $rc == 2 ]] && grep -q "materials.ground.plastic_viscosity: was 17000.0, now 20000.0" <<<"$out" ||
  fail "a changed scenario was not refused with its difference (exit $rc): $out"
out=$("$bin" uct --resume term --force 2>&1); [[ $? == 2 ]] || fail "--resume --force accepted: $out"
out=$("$bin" run --resume ref 2>&1); [[ $? == 2 ]] && grep -q "no intact checkpoint" <<<"$out" ||
  fail "resuming a finished run: $out"
cp -r term term_copy
"$bin" uct --resume term --threads 1 --quiet >/dev/null || fail "resume after SIGTERM failed"
same_uct ref term

# 3. A damaged newest checkpoint: the one before it is used.
kill_at KILL 30 damaged/uct.csv -- "$bin" uct "${uct[@]}" --out damaged --checkpoint-steps 5
newest=$(ls damaged/checkpoints/*.ckpt | tail -1)
head -c 1000 "$newest" >"$newest.cut" && mv "$newest.cut" "$newest"
out=$("$bin" uct --resume damaged --quiet 2>&1) || fail "resume past a damaged checkpoint failed: $out"
grep -q "not a usable checkpoint.*trying an older one" <<<"$out" || fail "no warning about the damaged checkpoint: $out"
same_uct ref damaged

# 4. A checkpoint that cannot be written (a folder squats on the name of the
# next one, so its rename fails as a full disk makes a write fail): the run
# stops with exit 1 and a message naming it; the last good checkpoint is
# untouched and still resumes.
last=$(ls term_copy/checkpoints/step_*.ckpt)
step=$(basename "$last" .ckpt); step=$((10#${step#step_}))
mkdir -p "term_copy/checkpoints/$(printf 'step_%012d.ckpt' $((step + 3)))/squat"
before=$(md5sum <"$last")
out=$("$bin" uct --resume term_copy --checkpoint-steps 3 --quiet 2>&1); rc=$?
[[ $rc == 1 ]] && grep -q "the checkpoint could not be written" <<<"$out" ||
  fail "a failed checkpoint write: exit $rc: $out"
[[ $(md5sum <"$last") == "$before" ]] || fail "the last good checkpoint was replaced"
ls -a term_copy/checkpoints | grep -q '\.tmp' && fail "a temporary file was left: $(ls -a term_copy/checkpoints)"
rm -r term_copy/checkpoints/step_*.ckpt/
"$bin" uct --resume term_copy --quiet >/dev/null || fail "resume after the failed checkpoint write failed"
same_uct ref term_copy

# 5. A disk that fills (tmpfs, where this machine lets root mount one). Its
# frames would not fit, which is refused before the run (exit 2); with
# --allow-large the run goes on and the disk fills while it writes.
mkdir full
if mount -t tmpfs -o size=600k tmpfs full 2>/dev/null; then
  out=$("$bin" uct "${uct[@]}" --out full/run --checkpoint-steps 2 2>&1); rc=$?
  [[ $rc == 2 ]] && grep -q "frames would take about .* more than the .* free" <<<"$out" ||
    fail "frames that do not fit on the disk: exit $rc: $out"
  [[ ! -e full/run ]] || fail "the refused run created its folder"
  out=$("$bin" uct "${uct[@]}" --out full/run --checkpoint-steps 2 --allow-large 2>&1); rc=$?
  [[ $rc == 1 ]] && grep -qi "no space left on device" <<<"$out" || fail "a full disk: exit $rc: $out"
  echo "full disk: $(tail -1 <<<"$out")"
  # A read-only file system stops even root (permissions do not).
  mkdir readonly
  mount -t tmpfs -o size=100k,ro tmpfs readonly || fail "mounting a read-only tmpfs failed"
  out=$("$bin" uct "${uct[@]}" --out readonly/run --allow-large 2>&1); rc=$?
  [[ $rc == 1 ]] && grep -qi "read-only file system" <<<"$out" || fail "a read-only folder: exit $rc: $out"
else
  echo "note: cannot mount a tmpfs here; the full-disk and read-only cases were not run"
fi

# 6. `mpsoil run` of a plain scenario: log.csv (less timings) and frames.
# The pressure solve uses AMG (automatic only from 10,000 unknowns) on enough
# particles for a coarse level, so that its hierarchy is carried over steps
# (pressure.preconditioner_reuse, 10 by default) and checkpoints must wait
# for a fresh set-up to resume bitwise.
run=("$src/examples/dam_break_2d.toml" --set simulation.end_time=0.3s --set simulation.particle_spacing=3.65mm
     --set pressure.preconditioner=amg --threads 2 --quiet)
"$bin" run "${run[@]}" --out run_ref >/dev/null || fail "the reference run failed"
n=$(rows run_ref/log.csv)
cols=$(head -1 run_ref/log.csv | tr ',' '\n' | grep -vn '^t_\|^wall_time' | cut -d: -f1 | paste -sd,)
same_run() {  # same_run DIR: log.csv (less timings), PVD and frames as in run_ref
  cmp <(cut -d, -f"$cols" run_ref/log.csv) <(cut -d, -f"$cols" "$1/log.csv") || fail "$1: log.csv differs"
  cmp run_ref/particles.pvd "$1/particles.pvd" || fail "$1: particles.pvd differs"
  for f in run_ref/frames/*.vtu; do cmp "$f" "$1/frames/$(basename "$f")" || fail "$1: $(basename "$f") differs"; done
}
kill_at KILL $(( 50 + RANDOM % (n / 2) )) run_killed/log.csv -- "$bin" run "${run[@]}" --out run_killed --checkpoint-steps 25
"$bin" run --resume run_killed --quiet >/dev/null || fail "resume of a plain run failed"
same_run run_killed
# SIGTERM: the run goes on to a step whose solve sets up afresh, writes its
# checkpoint there and exits 143.
kill_at TERM $(( 20 + RANDOM % (n / 2) )) run_term/log.csv -- "$bin" run "${run[@]}" --out run_term
rc=$?
[[ $rc == 143 ]] || fail "run stopped by SIGTERM exited $rc, expected 143"
ls run_term/checkpoints/*.ckpt >/dev/null 2>&1 || fail "run stopped by SIGTERM left no checkpoint"
"$bin" run --resume run_term --quiet >/dev/null || fail "resume after SIGTERM failed"
same_run run_term

# 7. A study killed in the middle of a trial: on --resume the trial continues
# from its own last checkpoint (not from its start) and the results are those
# of the uninterrupted study.
cat >study.toml <<'TOML'
[uct]
particle_spacing = "5 mm"
duration = "90 s"
[sweep.vary]
density = ["1400 kg/m^3"]
TOML
study=(sweep study.toml --threads-per-run 2 --runs-at-once 1 --quiet)
"$bin" "${study[@]}" --out study_ref >/dev/null || fail "the reference sweep failed"
"$bin" "${study[@]}" --out study_killed --checkpoint-minutes 0.005 >/dev/null 2>&1 &
pid=$!
while kill -0 $pid 2>/dev/null && (( $(rows study_killed/trials/0001/uct.csv) < 30 )); do sleep 0.02; done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
ls study_killed/trials/0001/checkpoints/*.ckpt >/dev/null 2>&1 || fail "the second trial had no checkpoint when killed"
"$bin" "${study[@]}" --out study_killed --resume >/dev/null || fail "the resumed sweep failed"
grep -q "resuming .*checkpoints/step_" study_killed/trials/0001.log || fail "the cut trial started again from its start"
cmp study_ref/results.csv study_killed/results.csv || fail "the resumed sweep's results differ"
cmp study_ref/trials/0001/uct.csv study_killed/trials/0001/uct.csv || fail "the resumed trial's uct.csv differs"
echo "killed and resumed runs and studies are bitwise identical to uninterrupted ones"
