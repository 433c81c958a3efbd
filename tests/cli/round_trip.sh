#!/usr/bin/env bash
# Issue 34 item 5, the round trip from the laboratory to the site: calibrate
# the paper's soil (2-D UCT, 3 mm, the paper's method: tau_y = 60 kPa,
# eta_p free) to q_u = 60 kPa; take the fitted material by reference in a
# UCT file; write that UCT as an ordinary scenario (--write-scenario, into
# another folder, so the material file's path must be carried over) and run
# it with `mpsoil run`; q_u measured from the plain run's plate forces must
# equal the UCT's within 1 %, and the UCT's the calibration target within its
# tolerance.
set -euo pipefail
bin=$1
# shellcheck source=../tools/scratch_dir.sh
source "$2/tests/tools/scratch_dir.sh"
py() { python3 -c "import json, csv, sys; $1"; }

"$bin" calibrate --set uct.dimension=2 --target-strength "60 kPa" --out cal --threads-per-run 1 --quiet ||
  fail "calibration: exit $?"
test -s cal/material.toml || fail "the calibration wrote no material.toml"
printf '[uct]\ndimension = 2\nmaterial = "soil"\n\n[materials.soil]\nfrom = "cal/material.toml"\n' >lab.toml
"$bin" uct lab.toml --out lab --quiet >/dev/null || fail "UCT of the calibrated material: exit $?"
mkdir site
"$bin" uct lab.toml --write-scenario site/site.toml >/dev/null || fail "--write-scenario: exit $?"
grep -q 'from = .\.\./cal/material\.toml' site/site.toml || fail "the material path was not carried over: $(grep from site/site.toml)"
if grep -q '^\[uct\]' site/site.toml; then fail "the exported scenario still has [uct]"; fi
"$bin" run site/site.toml --out site_run --quiet >/dev/null || fail "mpsoil run of the exported scenario: exit $?"
# An existing file is not replaced without --force.
if "$bin" uct lab.toml --write-scenario site/site.toml 2>err.txt; then fail "--write-scenario replaced a file"; fi
grep -q "add --force" err.txt || fail "message: $(cat err.txt)"

py "
lab = json.load(open('lab/summary.json'))['qu_Pa']
rate, h0, l0 = 1.0 / 6000.0, 0.099, 0.003   # the paper's UCT: 1 %/min, H0 on the 3 mm lattice
best = 0.0
for r in csv.DictReader(open('site_run/log.csv')):
    t = float(r['time [s]'])
    strain = rate * t
    if strain > 0.15 + 1e-9: break
    area = float(r['fluid_particles [-]']) * l0 ** 2 / h0
    force = float(r['top_plate_force_y_pressure [N/m]']) + float(r['top_plate_force_y_viscous [N/m]'])
    best = max(best, force / area * (1.0 - strain))
gap = best / lab - 1.0
print('round trip: q_u %.2f kPa from mpsoil run, %.2f kPa from mpsoil uct (%+.3f %%); calibrated to 60 kPa' %
      (best / 1e3, lab / 1e3, 100 * gap))
assert abs(gap) < 0.01, gap
assert abs(lab / 60e3 - 1.0) < 0.01, lab
" || fail "q_u of the round trip"
echo "round trip passed"
