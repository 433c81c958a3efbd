#!/usr/bin/env bash
# Reliability at the edges (issue 40): each case a careless or hostile user
# tried, with the exit code and the message it must give. Data loss first.
set -uo pipefail
bin=$1; src=$2
tmp=$(mktemp -d); trap 'chmod -R u+w "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# expect CODE PATTERN -- command...: the exit code, and PATTERN (ERE) in the
# output; a command that hangs is killed after 60 s and fails the test.
expect() {
  local code=$1 pattern=$2; shift 3
  local out; out=$(timeout 60 "$@" 2>&1 </dev/null); local rc=$?
  [[ $rc == "$code" ]] || fail "exit $rc (expected $code) from: $* -> $out"
  [[ -z $pattern ]] || grep -qE -- "$pattern" <<<"$out" || fail "output of '$*' lacks /$pattern/: $out"
  last_output=$out
}
tank=$src/examples/tank_2d.toml
short=(--set simulation.end_time=0.02 --quiet)
cd "$tmp" || exit 1

# --- Data loss ---------------------------------------------------------------
# The issue's own case: a folder of the user's with names mpsoil also writes.
mkdir -p d/frames; echo x > d/measured.csv; echo y > d/frames/holiday.jpg
expect 2 "holds frames, measured.csv but no manifest" -- "$bin" run "$tank" --out d --force "${short[@]}"
[[ -f d/measured.csv && -f d/frames/holiday.jpg ]] || fail "--force removed files it did not write"
# The same through an --out that is a symlink.
ln -s d dlink
expect 2 "no manifest" -- "$bin" run "$tank" --out dlink --force "${short[@]}"
[[ -f d/measured.csv && -f d/frames/holiday.jpg ]] || fail "--force through a symlink removed files"
# / and the home folder are never cleaned.
expect 2 "--force refused for the output folder /" -- "$bin" run "$tank" --out / --force "${short[@]}"
mkdir -p home; echo keep > home/notes.csv
expect 2 "does not clean a root or home folder" -- env HOME="$tmp/home" "$bin" run "$tank" --out "$tmp/home" --force "${short[@]}"
[[ -f home/notes.csv ]] || fail "the home folder was touched"
# A folder of an earlier run: --force removes exactly what that run wrote.
expect 0 "" -- "$bin" run "$tank" --out r "${short[@]}"
[[ -f r/.mpsoil-run ]] || fail "no manifest written"
grep -q '^path frames/particles_000000.vtu$' r/.mpsoil-run || fail "the manifest does not list the frames"
echo mine > r/notes.txt; echo mine > r/frames/holiday.jpg; echo mine > r/my_data.csv
touch r/frames/.particles_000001.vtu.tmp.123.4   # a temporary of a killed atomic write
expect 2 "already holds results.*--force" -- "$bin" run "$tank" --out r "${short[@]}"
expect 0 "" -- "$bin" run "$tank" --out r --force "${short[@]}"
[[ -f r/notes.txt && -f r/frames/holiday.jpg && -f r/my_data.csv ]] || fail "--force removed the user's files"
[[ ! -e r/frames/.particles_000001.vtu.tmp.123.4 ]] || fail "--force left a temporary of a listed file"
# A frames/ replaced by a link into the user's files is neither followed by
# the clean-up nor written through.
mkdir -p photos; echo p > photos/particles_000000.vtu
rm -rf r/frames && ln -s "$tmp/photos" r/frames
expect 2 "r/frames, which the earlier run made, is now a symbolic link" -- "$bin" run "$tank" --out r --force "${short[@]}"
[[ $(cat photos/particles_000000.vtu) == p ]] || fail "a file behind the link was changed"
# sweep --force: the trials' own folders are cleaned by their manifests; a
# file of the user's in trials/ stays.
cat > study.toml <<'TOML'
[uct]
dimension = 2
particle_spacing = "5 mm"
plate_thickness = "15 mm"
duration = "60 s"
[time_step]
dt_max = "20 s"
[sweep.vary]
density = ["1500 kg/m^3", "1600 kg/m^3"]
TOML
expect 0 "" -- "$bin" sweep study.toml --out s --threads-per-run 1 -q
echo mine > s/trials/mine.txt
expect 0 "" -- "$bin" sweep study.toml --out s --force --threads-per-run 1 -q
[[ -f s/trials/mine.txt ]] || fail "sweep --force removed a file of the user's in trials/"
[[ -f s/results.csv && -d s/trials/0001 ]] || fail "the sweep did not write its results after --force"

# --- Two runs, one folder ----------------------------------------------------
"$bin" run "$tank" --out busy --set simulation.end_time=2 --quiet &
first=$!
for _ in $(seq 50); do [[ -f busy/log.csv ]] && break; sleep 0.1; done
expect 2 "is in use by another mpsoil process.*pid $first" -- "$bin" run "$tank" --out busy --force "${short[@]}"
kill -TERM $first; wait $first
[[ $(grep -c '^time' busy/log.csv) == 1 ]] || fail "log.csv of the first run has a second header"
# A checkpoint copied from another run is refused.
"$bin" run "$tank" --out other --set simulation.end_time=2 --quiet &
second=$!
for _ in $(seq 50); do [[ -f other/log.csv ]] && break; sleep 0.1; done
kill -TERM $second; wait $second
[[ -n $(ls busy/checkpoints) && -n $(ls other/checkpoints) ]] || fail "the stopped runs wrote no checkpoint"
rm -f other/checkpoints/*; cp busy/checkpoints/* other/checkpoints/
expect 2 "was written by another run" -- "$bin" run --resume other
# A step longer than what is left of end_time is clipped to it.
expect 0 "" -- "$bin" run "$tank" --out clip --set simulation.end_time=0.02 --set time_step.dt_initial=10s \
  --set time_step.dt_max=10s --quiet
frames=$(grep -c '<DataSet' clip/particles.pvd)
[[ $frames == 51 ]] || fail "end_time 0.02 s with 10 s steps wrote $frames frames, not 51"
last_t=$(tail -1 clip/log.csv | cut -d, -f1)
python3 -c "import sys; t=float('$last_t'); sys.exit(0 if abs(t-0.02) < 1e-12 else 1)" || fail "the run ended at t = $last_t s"

# --- Late or misleading failures, refused up front ---------------------------
cp "$tank" overlap.toml
printf '[[bodies]]\nname = "second"\nrole = "fluid"\nmaterial = "water"\nshape = "box"\nmin = [0.1, 0.1]\nmax = [0.3, 0.3]\n' >> overlap.toml
expect 2 "overlap.toml:[0-9]+:1: fluid bodies 'column' and 'second' overlap" -- "$bin" check overlap.toml
cp "$tank" domain.toml
printf '[domain]\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]\n' >> domain.toml
expect 2 "body 'tank' reaches from .* outside the \[domain\]" -- "$bin" check domain.toml
sed 's/preset = "water"/preset = "water"\nviscosity = 1e308/' "$tank" > visc.toml
expect 2 "visc.toml:[0-9]+:[0-9]+: \[materials.water\] viscosity: 1e\+308 Pa\*s is out of range; allowed: \(0, 1e\+14\]" -- "$bin" check visc.toml
cp "$tank" tiny.toml
printf '[[bodies]]\nname = "speck"\nrole = "fluid"\nmaterial = "water"\nshape = "box"\nmin = [0.5, 0.5]\nmax = [0.505, 0.505]\n' >> tiny.toml
expect 2 "body 'speck' makes no particle: it spans 0.005 x 0.005 m" -- "$bin" check tiny.toml
# A mesh in metres read as millimetres: a 50 um specimen, no particle.
mkdir -p mesh && cp "$src"/examples/uct_from_stl/*.stl mesh/
sed 's/unit = "mm"/unit = "mm"\nscale = 0.001/' "$src/examples/uct_from_stl/uct_from_stl.toml" > mesh/scaled.toml
expect 2 "body 'specimen' makes no particle.*set .unit. to match" -- "$bin" check mesh/scaled.toml
# A first step far past the end is clipped: the same q_u as the default
# step (the 2-D paper UCT: 75.22 kPa at 100 steps), and a warning about the step.
expect 0 "q_u = 7[45]\.[0-9]+ kPa" -- "$bin" uct --set uct.dimension=2 \
  --set time_step.dt_max=1000s --set time_step.dt_initial=1000s --out uct_big_step --quiet
grep -q "warning: a step may compress the specimen by up to 1 % strain" <<<"$last_output" || fail "no warning: $last_output"

# --- Terminal safety ---------------------------------------------------------
cp "$tank" esc.toml
printf '[[bodies]]\nname = "bad\\u001b[31mred"\nrole = "fluid"\nmaterial = "water"\nshape = "box"\nmin = [0.5, 0.5]\nmax = [0.6, 0.6]\n' >> esc.toml
expect 2 'name: "bad\\x1b\[31mred" holds a control character' -- "$bin" check esc.toml
if grep -q $'\x1b' <<<"$last_output"; then fail "a raw ESC reached the terminal"; fi

# --- Sizes before allocations ------------------------------------------------
# About 1e9 particles in 2-D: refused at once, from the estimate.
sed 's/particle_spacing = "10 mm"/particle_spacing = "0.02 mm"/' "$tank" > huge.toml
expect 2 "refused before the run: the run would need about .* of memory \(.* particles estimated from the geometry.*particle_spacing larger.*--allow-large" \
  -- "$bin" check huge.toml
# 5e7 particles in 2-D under a 4 GB address-space limit: refused, not bad_alloc.
sed 's/particle_spacing = "10 mm"/particle_spacing = "0.04 mm"/' "$tank" > big.toml
expect 2 "refused before the run.*address-space limit \(ulimit -v\)" -- bash -c "ulimit -v 4000000; exec \"$bin\" run big.toml --out big --quiet"
[[ ! -e big ]] || fail "a refused run created its output folder"

# --- Special files and bounded reads -----------------------------------------
mkfifo pipe.toml pipe.csv
expect 2 "pipe.toml: the scenario file is a named pipe \(FIFO\), not a regular file" -- "$bin" check pipe.toml
expect 2 "the measured curve .* is a character device" -- "$bin" calibrate --target-curve /dev/zero --out cz
expect 2 "is a named pipe" -- "$bin" calibrate --target-curve pipe.csv --out cp
expect 2 "the scenario file is a folder" -- "$bin" check "$tmp"
sed 's|file = "specimen.stl"|file = "/dev/zero"|' "$src/examples/uct_from_stl/uct_from_stl.toml" > mesh/dev.toml
expect 2 "/dev/zero: the mesh file is a character device" -- "$bin" check mesh/dev.toml
head -c 20000 /dev/zero | tr '\0' '#' > long.toml
expect 2 "has 20000 bytes, more than the limit of 16 KiB.*--input-limit scenario=SIZE" -- "$bin" check long.toml --input-limit scenario=16KiB
expect 2 "unknown kind 'scenery'" -- "$bin" check "$tank" --input-limit scenery=1MiB
# A mesh path that names a foreign text file: its content is not quoted.
printf 'root:*:20228:0:99999:7:::\ndaemon:*:20228:0:99999:7:::\n' > mesh/shadow
sed 's|file = "specimen.stl"|file = "shadow"|' "$src/examples/uct_from_stl/uct_from_stl.toml" > mesh/shadow.toml
expect 2 "shadow: a text file that is not an ASCII STL" -- "$bin" check mesh/shadow.toml
if grep -q 'root' <<<"$last_output"; then fail "the message quotes the foreign file: $last_output"; fi

echo "reliability: all cases passed"
