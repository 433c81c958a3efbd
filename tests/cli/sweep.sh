#!/usr/bin/env bash
# Issue 5: `mpsoil sweep` on the 2-D UCT: a grid of density x scheme; the
# results table, CSV and plot; a sweep killed mid-way resumes with no point
# run twice and the same results.csv; under `mpirun -n 2` the points are
# spread over the ranks and results.csv is byte-identical to the serial one.
set -euo pipefail
bin=$1
# shellcheck source=../tools/kill_after_trials.sh
source "$2/tests/tools/kill_after_trials.sh"
# shellcheck source=../tools/scratch_dir.sh
source "$2/tests/tools/scratch_dir.sh"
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

# A rate study (issue 35 item 3): the example at 2-D, four rates from 0.5 to
# 50 %/min. Below the critical rate (2.1 %/min) the specimen stays rigid,
# above it it flows: the report fits both branches and says what they fix.
"$bin" sweep "$2/examples/study_strain_rate.toml" --set uct.dimension=2 \
  --set 'sweep.vary.strain_rate={ from = "0.5 %/min", to = "50 %/min", count = 4, scale = "log" }' \
  --out rates --threads-per-run 1 --quiet || fail "rate study: exit $?"
grep -q "| 2.321 %/min | completed |" rates/results.md || fail "rate values not in %/min: $(cat rates/results.md)"
grep -q "## Rate dependence" rates/results.md || fail "no rate dependence in results.md"
test -s rates/rate_dependence.svg || fail "no rate_dependence.svg"
python3 -c "
import json
j = json.load(open('rates/rate_dependence.json'))
assert j['rigid_points'] >= 1 and j['flowing_points'] >= 2, j
assert j['apparent_yield_stress_Pa'] and j['apparent_rigid_viscosity_Pa_s'], j
assert not any(s.startswith('tau_y') for s in j['not_determined']), j['not_determined']
print('rate study: tau_y apparent %.4g kPa (input 60), eta_r apparent %.4g Pa s (input 8.502e7)' %
      (j['apparent_yield_stress_Pa'] / 1e3, j['apparent_rigid_viscosity_Pa_s']))
" || fail "rate_dependence.json"
# The slow rates alone: tau_y is named as not determined.
"$bin" sweep "$2/examples/study_strain_rate.toml" --set uct.dimension=2 \
  --set 'sweep.vary.strain_rate=["0.5 %/min", "1 %/min"]' --out slow --threads-per-run 1 --quiet ||
  fail "slow rate study: exit $?"
grep -q "not determined\*\*: tau_y" slow/results.md || fail "slow rates: tau_y not named: $(cat slow/results.md)"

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
