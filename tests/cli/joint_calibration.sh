#!/usr/bin/env bash
# Issue 35 item 4, the joint calibration, on cheap 2-D UCTs (3 mm, about a
# second each). Synthetic measurements of a known soil (the paper's ground:
# tau_y 60 kPa, eta_p 17000 Pa*s, C_y 1e-4): the stress-strain curve of the
# UCT at the paper's rate (1 %/min) and q_u of one at 20 %/min, where the
# specimen yields. Fitted from a start a factor 1.5-2 away with all three
# Bingham parameters free, in at most 20 simulations: tau_y within 2 % and
# inside its 95 % interval, eta_r = eta_p (1 + 1/(2 C_y)) within 3 %, both
# targets reproduced within their uncertainty. The paper's UCT alone
# (frictionless plates, where no particle yields) must leave tau_y "not
# determined", and say which test would determine it. Bad targets are
# refused (exit 2) before any simulation.
set -euo pipefail
bin=$1
# shellcheck source=../tools/scratch_dir.sh
source "$2/tests/tools/scratch_dir.sh"
py() { python3 -c "import json,sys; $1"; }

# The measurements, from the known soil.
"$bin" uct --set uct.dimension=2 --out slow --quiet >/dev/null || fail "slow UCT: exit $?"
"$bin" uct --set uct.dimension=2 --set "uct.strain_rate=20 %/min" --out fast --quiet >/dev/null ||
  fail "fast UCT: exit $?"
py "
import csv
rows = list(csv.DictReader(open('slow/uct.csv')))
with open('slow_curve.csv', 'w') as f:
    f.write('strain [%],stress [kPa]\n')
    for r in rows[10::10]:
        f.write('%.3f,%.3f\n' % (100 * float(r['strain [-]']), float(r['stress [Pa]']) / 1e3))
"
fast_qu=$(py "print('%.2f kPa' % (json.load(open('fast/summary.json'))['qu_Pa'] / 1e3))")

cat >joint.toml <<EOF
[uct]
dimension = 2
yield_stress = "40 kPa"
plastic_viscosity = "30000 Pa*s"
yield_parameter = 2e-4

[calibrate]
free = ["yield_stress", "plastic_viscosity", "yield_parameter"]

[[calibrate.targets]]
name = "UCT curve at 1 %/min"
curve = "slow_curve.csv"
uncertainty = "1 kPa"

[[calibrate.targets]]
name = "q_u at 20 %/min"
set = { strain_rate = "20 %/min" }
result = "q_u"
value = "$fast_qu"
uncertainty = "1 kPa"
EOF
"$bin" calibrate joint.toml --threads-per-run 1 --out joint >joint.log 2>joint.err ||
  fail "joint calibration: exit $? $(cat joint.err)"
py "
j = json.load(open('joint/calibration.json'))
f, lo, hi = j['fitted'], j['interval_95']['yield_stress'][0], j['interval_95']['yield_stress'][1]
assert j['converged'], j['message']
assert j['simulations'] <= 20, 'simulations: %d' % j['simulations']
tau = f['yield_stress']; eta_r = f['plastic_viscosity'] * (1 + 1 / (2 * f['yield_parameter']))
assert abs(tau / 60e3 - 1) < 0.02, 'tau_y %g' % tau
assert lo <= 60e3 <= hi, 'tau_y interval %g..%g misses 60 kPa' % (lo, hi)
assert j['determination']['yield_stress'] == 'determined', j['determination']
truth_r = 17000 * (1 + 1 / 2e-4)
assert abs(eta_r / truth_r - 1) < 0.03, 'eta_r %g, truth %g' % (eta_r, truth_r)
for t in j['targets']:
    assert t['rms_residual'] < 1, (t['name'], t['rms_residual'])
assert len(j['correlation']) == 3 and len(j['correlation'][0]) == 3
print('joint fit in %d simulations: tau_y = %.2f kPa [%.2f, %.2f], eta_r = %.4g Pa*s (%+.2f %%), %s' % (
    j['simulations'], tau / 1e3, lo / 1e3, hi / 1e3, eta_r, 100 * (eta_r / truth_r - 1), j['determination']))
"
for f in calibration.md report.html fit.svg material.toml; do test -s "joint/$f" || fail "joint/$f missing"; done
grep -q "95 % interval" joint/calibration.md || fail "calibration.md has no intervals"
grep -q "^## Correlation" joint/calibration.md || fail "calibration.md has no correlation matrix"
grep -q "mode = 'joint'" joint/material.toml || fail "material.toml does not say how it was fitted"
# The fitted material runs as it is.
printf '[uct]\ndimension = 2\n\n[materials.ground]\nfrom = "joint/material.toml"\n' >fitted.toml
"$bin" check fitted.toml >/dev/null 2>check.err || fail "check of the fitted material: $(cat check.err)"

# The paper's UCT alone: q_u does not depend on tau_y where nothing yields.
cat >paper_rate.toml <<'EOF'
[uct]
dimension = 2
plate_contact = "free_slip"
gravity = 0

[calibrate]
free = ["yield_stress", "plastic_viscosity", "yield_parameter"]

[[calibrate.targets]]
result = "q_u"
value = "60 kPa"
EOF
"$bin" calibrate paper_rate.toml --threads-per-run 1 --out paper --quiet 2>paper.err >/dev/null ||
  fail "paper-rate calibration: exit $? $(cat paper.err)"
grep -q "warning: yield_stress: not determined by these tests (no target responds to it); add a slump test" \
  paper.err || fail "no 'tau_y not determined' warning: $(cat paper.err)"
py "
j = json.load(open('paper/calibration.json'))
assert j['determination']['yield_stress'] == 'not determined', j['determination']
lo, hi = j['interval_95']['yield_stress']
assert abs(lo / 10e3 - 1) < 1e-9 and abs(hi / 300e3 - 1) < 1e-9, ('only the bounds limit tau_y', lo, hi)
assert len(j['determined_combinations']) == 1, j.get('determined_combinations')
d = j['determined_combinations'][0]['direction']
assert abs(d[0]) < 1e-3 and abs(d[1] + d[2]) < 0.1, d  # ln eta_p - ln C_y: eta_r
print('paper rate alone: tau_y not determined; the data fix %+.2f ln eta_p %+.2f ln C_y' % (d[1], d[2]))
"

# One joint calibration per for_each value, with a summary of them.
cat >per_size.toml <<EOF
[uct]
dimension = 2
yield_stress = "40 kPa"

[calibrate]
free = ["yield_stress"]

[calibrate.for_each]
particle_spacing = ["3 mm", "4 mm"]

[[calibrate.targets]]
set = { strain_rate = "20 %/min" }
result = "q_u"
value = "$fast_qu"
uncertainty = "1 kPa"
EOF
"$bin" calibrate per_size.toml --threads-per-run 1 --out per_size --quiet >/dev/null 2>per_size.err ||
  fail "joint calibration per size: exit $? $(cat per_size.err)"
py "
j = json.load(open('per_size/summary.json'))
c = j['calibrations']
assert [x['value'] for x in c] == ['3 mm', '4 mm'], c
for x in c:
    assert x['converged'] and x['trials'] > 2, x  # it had to move from 40 kPa
    lo, hi = x['interval_95']['yield_stress']
    assert lo <= x['fitted']['yield_stress'] <= hi, x
    assert open('per_size/' + x['report'] + '/calibration.md').read().startswith('# Joint calibration')
print('per size: tau_y = %s kPa' % ', '.join('%.2f' % (x['fitted']['yield_stress'] / 1e3) for x in c))
"
grep -q "| yield_stress = .* (determined) |" per_size/summary.md ||
  fail "summary.md lists no joint fits: $(cat per_size/summary.md)"

# Bad input: exit 2, no simulation.
bad() {
  local expected=$1
  shift
  printf '[uct]\ndimension = 2\n[calibrate]\nfree = ["yield_stress"]\n[[calibrate.targets]]\n%s\n' "$1" >bad.toml
  set +e
  "$bin" calibrate bad.toml --out bad --force 2>bad.err >/dev/null
  local code=$?
  set -e
  [[ $code == 2 ]] || fail "'$1': exit $code, expected 2"
  grep -q "$expected" bad.err || fail "'$1': message '$(cat bad.err)' lacks '$expected'"
  [[ ! -d bad/trials ]] || fail "'$1': a simulation ran"
}
bad "did you mean 'q_u'" "result = 'qu'"
bad "has no unit" $'result = "q_u"\nvalue = "60"'
bad "did you mean 'strain_rate'" $'set = { strain_rat = "1 %/min" }\nresult = "q_u"\nvalue = "60 kPa"'
bad "none.csv" $'curve = "none.csv"'
echo "joint calibration: ok"
