#!/usr/bin/env bash
# report.html opens in a browser (issue 39 item 5): a UCT, a run, a sweep and
# a calibration each write one beside their results, and headless Chromium
# renders each; the rendered page must hold its plots (inline SVG) and its
# tables, with the figures of the run.
set -euo pipefail
bin=$1
# shellcheck source=../tools/scratch_dir.sh
source "$2/tests/tools/scratch_dir.sh"
browser=$(command -v chromium || command -v chromium-browser || true)
[[ -n $browser ]] || { echo "chromium not found (scripts/install-deps.sh --with-tests installs it): skipped"; exit 77; }
render() {  # the DOM after the page loaded
  "$browser" --headless --no-sandbox --disable-gpu --user-data-dir="$tmp/profile" --dump-dom "file://$tmp/$1" 2>/dev/null
}
count() { grep -o "$1" | wc -l; }

"$bin" uct --set uct.dimension=2 --set uct.particle_spacing=5mm --out uct --quiet >/dev/null
render uct/report.html >uct.dom
[[ $(count "<svg" <uct.dom) -ge 1 ]] || fail "UCT report: no plot"
[[ $(count "<table" <uct.dom) -ge 2 ]] || fail "UCT report: no summary and parameter tables"
qu=$(python3 -c "import json; print('%.2f' % (json.load(open('uct/summary.json'))['qu_Pa'] / 1e3))")
grep -q "q_u = $qu kPa" uct.dom || fail "UCT report: q_u = $qu kPa not on the page"
grep -q "materials.ground" uct.dom || fail "UCT report: the parameters are missing"

"$bin" run "$2/examples/hydrostatic_2d.toml" --set simulation.end_time=0.05 --out run --quiet >/dev/null
render run/report.html >run.dom
[[ $(count "<svg" <run.dom) -ge 1 && $(count "<table" <run.dom) -ge 2 ]] || fail "run report: plots or tables missing"
grep -q ">tank<" run.dom || fail "run report: the wall force plot lacks the tank"

printf '[uct]\ndimension = 2\nparticle_spacing = "5 mm"\n\n[sweep]\ntitle = "density"\n\n[sweep.vary]\ndensity = ["1600 kg/m^3", "1200 kg/m^3"]\n' >sweep.toml
"$bin" sweep sweep.toml --out sweep --threads-per-run 1 --quiet >/dev/null
render sweep/report.html >sweep.dom
[[ $(count "<svg" <sweep.dom) -ge 1 ]] || fail "sweep report: no curves"
grep -q "<td>1200 kg/m^3</td>" sweep.dom || fail "sweep report: the results table is missing"

"$bin" calibrate --set uct.dimension=2 --set uct.particle_spacing=5mm --target-strength "60 kPa" --out cal \
  --threads-per-run 1 --quiet >/dev/null || fail "calibration: exit $?"
render cal/report.html >cal.dom
[[ $(count "<svg" <cal.dom) -ge 1 && $(count "<table" <cal.dom) -ge 1 ]] || fail "calibration report: plot or table missing"
grep -q "Converged" cal.dom || fail "calibration report: the outcome is missing"
echo "report.html rendered by $("$browser" --version 2>/dev/null | head -1): uct, run, sweep, calibration"
