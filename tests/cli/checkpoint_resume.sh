#!/usr/bin/env bash
# Issue 7 items 1, 2 and 7 (checkpoint and restart): a UCT killed with
# SIGKILL at a random step and resumed with `mpsoil uct --resume` gives
# results bitwise identical to an uninterrupted run — uct.csv, the summary
# (less its wall time), the PVD and every frame; the same for `mpsoil run`
# (log.csv less its timing columns). SIGTERM writes a checkpoint and exits
# 143; a changed scenario is refused with the difference named; a damaged
# newest checkpoint falls back to the one before; a checkpoint that cannot
# be written (file size limit, and a full disk where tmpfs can be mounted)
# stops the run with a clear error and leaves the last good checkpoint.
set -uo pipefail
bin=$1; src=$2
tmp=$(mktemp -d)
cleanup() { mountpoint -q "$tmp/full" 2>/dev/null && umount "$tmp/full"; rm -rf "$tmp"; }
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

uct=(--set uct.particle_spacing=5mm --set uct.duration=150s --threads 2 --quiet)
"$bin" uct "${uct[@]}" --out ref >/dev/null || fail "the reference UCT failed"
steps=$(( $(rows ref/uct.csv) - 2 ))

# 1. SIGKILL at a random step (reported, so a failure can be replayed).
at=$(( 6 + RANDOM % (steps - 10) ))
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

# 4. A checkpoint that cannot be written: the run stops with exit 1 and a
# message naming it; the last good checkpoint is still there and resumes.
size=$(stat -c %s term_copy/checkpoints/*.ckpt)
before=$(md5sum term_copy/checkpoints/*.ckpt)
out=$(bash -c "trap '' XFSZ; ulimit -f $(( size / 1024 - 8 )); exec \"\$@\"" _ \
      "$bin" uct --resume term_copy --checkpoint-steps 3 --quiet 2>&1); rc=$?
[[ $rc == 1 ]] && grep -q "the checkpoint could not be written" <<<"$out" ||
  fail "a failed checkpoint write: exit $rc: $out"
[[ $(md5sum term_copy/checkpoints/step_*.ckpt | head -1) == "$before" ]] || fail "the last good checkpoint was replaced"
ls term_copy/checkpoints | grep -qv '\.ckpt$' && fail "a temporary file was left: $(ls term_copy/checkpoints)"
"$bin" uct --resume term_copy --quiet >/dev/null || fail "resume after the failed checkpoint write failed"
same_uct ref term_copy

# 5. A disk that fills (tmpfs, where this machine lets root mount one).
mkdir full
if mount -t tmpfs -o size=600k tmpfs full 2>/dev/null; then
  out=$("$bin" uct "${uct[@]}" --out full/run --checkpoint-steps 2 2>&1); rc=$?
  [[ $rc == 1 ]] && grep -qi "no space left on device" <<<"$out" || fail "a full disk: exit $rc: $out"
  echo "full disk: $(tail -1 <<<"$out")"
else
  echo "note: cannot mount a tmpfs here; the full-disk case was not run"
fi

# 6. `mpsoil run` of a plain scenario: log.csv (less timings) and frames.
run=("$src/examples/dam_break_2d.toml" --set simulation.end_time=0.6s --threads 2 --quiet)
"$bin" run "${run[@]}" --out run_ref >/dev/null || fail "the reference run failed"
n=$(rows run_ref/log.csv)
kill_at KILL $(( 50 + RANDOM % (n - 100) )) run_killed/log.csv -- "$bin" run "${run[@]}" --out run_killed --checkpoint-steps 25
"$bin" run --resume run_killed --quiet >/dev/null || fail "resume of a plain run failed"
cols=$(head -1 run_ref/log.csv | tr ',' '\n' | grep -vn '^t_\|^wall_time' | cut -d: -f1 | paste -sd,)
cmp <(cut -d, -f"$cols" run_ref/log.csv) <(cut -d, -f"$cols" run_killed/log.csv) || fail "run: log.csv differs"
cmp run_ref/particles.pvd run_killed/particles.pvd || fail "run: particles.pvd differs"
for f in run_ref/frames/*.vtu; do cmp "$f" "run_killed/frames/$(basename "$f")" || fail "run: $(basename "$f") differs"; done
echo "killed and resumed runs are bitwise identical to uninterrupted ones"
