#!/usr/bin/env bash
# Issue 5: `mpsoil sweep` on the 2-D UCT: a grid of density x scheme; the
# results table, CSV and plot; a sweep killed mid-way resumes with no point
# run twice and the same results.csv; under `mpirun -n 2` the points are
# spread over the ranks and results.csv is byte-identical to the serial one.
set -euo pipefail
bin=$1
# shellcheck source=../tools/kill_after_trials.sh
source "$2/tests/tools/kill_after_trials.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }
cat >study.toml <<'TOML'
[uct]
dimension = 2
duration = "600 s"

[sweep]
title = "density and scheme"

[sweep.vary]
density = ["1600 kg/m^3", "1172 kg/m^3", "793 kg/m^3"]
"solver.scheme" = ["consistent", "classic"]
TOML
"$bin" sweep study.toml --out serial --threads-per-run 1 --quiet || fail "serial sweep: exit $?"
[[ $(wc -l <serial/results.csv) -eq 7 ]] || fail "results.csv should have 6 points: $(cat serial/results.csv)"
grep -q "| 1172 kg/m^3 | classic | completed |" serial/results.md || fail "results.md: $(cat serial/results.md)"
test -s serial/curves.svg || fail "no curves.svg"
if grep -q ",failed," serial/results.csv; then fail "a point failed: $(cat serial/results.csv)"; fi

# Killed after two points, resumed.
"$bin" sweep study.toml --out killed --threads-per-run 1 --runs-at-once 1 --quiet &
kill_after_trials killed/journal.jsonl 2 $!
"$bin" sweep study.toml --out killed --threads-per-run 1 --resume >resume.log || fail "resume: exit $?"
cmp serial/results.csv killed/results.csv || fail "the resumed sweep's results differ from the serial ones"
python3 -c "
import json
keys = [json.dumps(json.loads(l)['settings']) for l in open('killed/journal.jsonl').readlines()[1:]]
assert len(keys) == 6 and len(set(keys)) == 6, keys
"
grep -q "from the journal" resume.log || fail "the resumed sweep did not reuse the journal"

# The same sweep on two MPI ranks.
command -v mpirun >/dev/null || { echo "mpirun not found: MPI part skipped"; exit 0; }
as_root=()
[[ $(id -u) -eq 0 ]] && as_root=(--allow-run-as-root)
mpirun "${as_root[@]}" --oversubscribe -n 2 "$bin" sweep study.toml --out mpi --threads-per-run 1 >mpi.log 2>&1 ||
  fail "mpirun sweep: $(tail -5 mpi.log)"
grep -q "2 MPI ranks" mpi.log || fail "the sweep did not run on 2 ranks: $(head -3 mpi.log)"
cmp serial/results.csv mpi/results.csv || fail "MPI results differ from the serial ones"
# A calibration on two ranks: the same answer as a serial one.
cal=(calibrate --set uct.dimension=2 --target-strength "60 kPa" --threads-per-run 1 --quiet)
"$bin" "${cal[@]}" --out cal_serial >/dev/null || fail "serial calibration"
mpirun "${as_root[@]}" --oversubscribe -n 2 "$bin" "${cal[@]}" --out cal_mpi >cal_mpi.log 2>&1 ||
  fail "mpirun calibration: $(tail -5 cal_mpi.log)"
python3 -c "
import json
a = json.load(open('cal_serial/calibration.json')); b = json.load(open('cal_mpi/calibration.json'))
assert a['converged'] and a['fitted'] == b['fitted'], (a['fitted'], b['fitted'])
"
echo "sweep tests passed (serial, resumed and 2-rank MPI results identical; 2-rank calibration identical)"
