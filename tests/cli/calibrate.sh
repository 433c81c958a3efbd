#!/usr/bin/env bash
# Issue 5: `mpsoil calibrate` on a cheap UCT (the 2-D section at 3 mm, about
# a second per trial). Reaches the target within 1 % in at most 8 trials
# from the default bounds; a calibration killed with SIGKILL resumes to the
# same answer with no trial run twice and no orphan trial process; an upper
# bound whose specimen collapses still converges; an unreachable target
# ends with exit code 4 and the closest trial; NLopt fits two parameters to
# a curve; bad input is refused (exit 2) before any simulation.
set -euo pipefail
bin=$1
# shellcheck source=../tools/kill_after_trials.sh
source "$2/tests/tools/kill_after_trials.sh"
# shellcheck source=../tools/scratch_dir.sh
source "$2/tests/tools/scratch_dir.sh"
py() { python3 -c "import json,sys; $1"; }
loud=(--set uct.dimension=2 --threads-per-run 1)
common=("${loud[@]}" --quiet)

# 1. The paper's method (tau_y fixed at the target, C_y fixed, eta_p free).
"$bin" calibrate "${common[@]}" --target-strength "60 kPa" --out a || fail "calibration a: exit $?"
py "
j = json.load(open('a/calibration.json'))
q = j['best']['qu_Pa']
assert j['converged'], 'not converged'
assert j['trials_run'] <= 8, 'trials: %d' % j['trials_run']
assert abs(q / 60e3 - 1) <= 0.01, 'q_u %g' % q
print('converged in %d trials: eta_p = %.1f Pa*s, q_u = %.2f kPa' % (j['trials_run'], j['fitted']['plastic_viscosity'], q / 1e3))
"
test -s a/calibration.md && test -s a/trials.svg || fail "report missing"
grep -q "Converged" a/calibration.md || fail "calibration.md does not say converged"

# 1b. The fitted soil as a material file: a UCT that takes it by `from`
#     gives the best trial's q_u (the same soil, bit for bit), and under the
#     other scheme the run warns that it is another soil.
test -s a/material.toml || fail "calibration a wrote no material.toml"
printf '[uct]\ndimension = 2\n\n[materials.ground]\nfrom = "a/material.toml"\n' >fitted.toml
"$bin" uct fitted.toml --out fitted --quiet 2>fitted.err || fail "the UCT of the fitted material: exit $?"
py "
a = json.load(open('a/calibration.json')); f = json.load(open('fitted/summary.json'))
assert abs(f['qu_Pa'] / a['best']['qu_Pa'] - 1) < 1e-12, (f['qu_Pa'], a['best']['qu_Pa'])
print('material.toml: q_u = %.2f kPa, the best trial\'s' % (f['qu_Pa'] / 1e3))
"
[[ ! -s fitted.err ]] || fail "a warning under the scheme it was fitted with: $(cat fitted.err)"
"$bin" check fitted.toml --set solver.scheme=classic 2>classic.err >/dev/null || fail "check: exit $?"
grep -q "calibrated under the consistent scheme, and this scenario runs the classic scheme" classic.err ||
  fail "no warning for the other scheme: $(cat classic.err)"

# 2. Killed with SIGKILL after the first trial (the second is running), then resumed.
"$bin" calibrate "${common[@]}" --target-strength "60 kPa" --out b --runs-at-once 1 &
kill_after_trials b/journal.jsonl 1 $!
sleep 0.5
if pgrep -f "$tmp/b/trials" >/dev/null; then fail "a trial process outlived the killed calibration"; fi
done_before=$(($(wc -l <b/journal.jsonl) - 1))
"$bin" calibrate "${loud[@]}" --target-strength "60 kPa" --out b --resume >resume.log || fail "resume: exit $?"
py "
a = json.load(open('a/calibration.json')); b = json.load(open('b/calibration.json'))
assert a['fitted'] == b['fitted'], (a['fitted'], b['fitted'])
assert b['trials_reused'] == $done_before, 'reused %d, journal had $done_before' % b['trials_reused']
assert b['trials_run'] + b['trials_reused'] == len(a['trials']), 'trial counts differ'
keys = [json.dumps(json.loads(l)['settings']) for l in open('b/journal.jsonl').readlines()[1:]]
assert len(keys) == len(set(keys)), 'a trial ran twice'
print('resumed: %d trials reused, %d run, same eta_p' % (b['trials_reused'], b['trials_run']))
"
grep -q "from the journal" resume.log || fail "the resumed run did not say which trials it reused"
"$bin" calibrate "${common[@]}" --target-strength "61 kPa" --out b --resume 2>changed.err && fail "resume with a changed input"
grep -q "input changed" changed.err || fail "no 'input changed' message: $(cat changed.err)"

# 3. C_y free, starting from a soil that collapses (C_y = 5e-3; the trial
#    exits with code 3), with an upper bound 1e-2 that collapses too.
"$bin" calibrate "${common[@]}" --set uct.yield_parameter=5e-3 --target-strength "50 kPa" --free yield_parameter \
  --bounds "yield_parameter=1e-5:1e-2" --set calibrate.fix_yield_stress=false --out c || fail "calibration c: exit $?"
py "
j = json.load(open('c/calibration.json'))
assert j['converged'] and j['trials_run'] <= 8, (j['converged'], j['trials_run'])
assert any(t['status'] == 'collapsed' for t in j['trials']), 'no collapsed trial'
print('collapsed upper bound: converged in %d trials, C_y = %.3g' % (j['trials_run'], j['fitted']['yield_parameter']))
"

# 4. Unreachable: no eta_p in the bounds gives 5 MPa.
set +e
"$bin" calibrate "${common[@]}" --target-strength "5000 kPa" --out d 2>d.err
rc=$?
set -e
[[ $rc -eq 4 ]] || fail "unreachable target: exit $rc, expected 4"
grep -q "below the target at the bound" d.err && grep -q "closest trial" d.err || fail "message: $(cat d.err)"
[[ $(($(wc -l <d/journal.jsonl) - 1)) -eq 2 ]] || fail "an unreachable target should cost two trials (the start, then the bound)"

# 5. Two parameters (NLopt) fitted to a curve made by the model itself.
"$bin" uct --set uct.dimension=2 --set uct.plastic_viscosity=22000 --set uct.yield_parameter=2e-4 --out t --quiet \
  --threads 1 >/dev/null
py "
import csv
rows = list(csv.DictReader(open('t/uct.csv')))[1:]
with open('target.csv', 'w') as f:
    f.write('strain [-],stress [Pa]\n')
    for r in rows[4::5]: f.write('%s,%s\n' % (r['strain [-]'], r['stress [Pa]']))
"
"$bin" calibrate "${common[@]}" --target-curve target.csv --free plastic_viscosity --free yield_parameter \
  --set calibrate.fix_yield_stress=false --max-trials 40 --out e || fail "curve fit: exit $?"
py "
j = json.load(open('e/calibration.json'))
assert j['converged'], j.get('message')
print('curve fit (2 parameters): %d trials, eta_p/C_y = %.3g (target %.3g)' % (j['trials_run'],
      j['fitted']['plastic_viscosity'] / j['fitted']['yield_parameter'], 22000 / 2e-4))
"

# 6. Bad input: exit 2, a clear message, no trial started.
expect_refusal() {
  local what=$1 pattern=$2
  shift 2
  set +e
  "$bin" calibrate "${common[@]}" --out bad "$@" 2>bad.err
  local rc=$?
  set -e
  [[ $rc -eq 2 ]] || fail "$what: exit $rc, expected 2"
  grep -q "$pattern" bad.err || fail "$what: message lacks '$pattern': $(cat bad.err)"
  [[ ! -e bad/trials ]] || fail "$what: a trial was started"
}
expect_refusal "reversed bounds" "reversed" --target-strength "60 kPa" --bounds "plastic_viscosity=5e4:5e3"
expect_refusal "empty bounds" "empty" --target-strength "60 kPa" --bounds "plastic_viscosity=5e4:5e4"
expect_refusal "target 0" "target_strength" --target-strength "0 kPa"
expect_refusal "unknown parameter" "plastic_viscosity" --target-strength "60 kPa" --free plastic_viscosty
expect_refusal "no target" "no target"
printf 'strain [-],stress [Pa]\n0.01,1e4\n0.005,2e4\n0.02,3e4\n' >down.csv
expect_refusal "non-monotonic curve" "down.csv:3" --target-curve down.csv
printf 'strain [-]\n0.01\n0.02\n' >onecol.csv
expect_refusal "missing column" "no stress column" --target-curve onecol.csv
printf 'strain,stress\n1,60\n2,80\n' >nounits.csv
expect_refusal "header without units" "has no unit" --target-curve nounits.csv
printf 'strain [-],stress [kPa]\n1,60\n2,80\n' >percent.csv
expect_refusal "strain in percent headed as a fraction" "strain \\[%\\]" --target-curve percent.csv
printf 'strain [%%],stress [Pa]\n1,0.06\n2,0.08\n' >kpa.csv
expect_refusal "stress in kPa headed as Pa" "largest stress" --target-curve kpa.csv
echo "calibration tests passed"
