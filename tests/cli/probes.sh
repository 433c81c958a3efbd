#!/usr/bin/env bash
# [[probes]] (issue 39 item 2): a point, a line, a surface height, a body
# force and a flux probe on the 2-D hydrostatic column (consistent scheme,
# 20 steps). Each must write its CSV with units in the header, one row per
# log.csv row, and its plot; and each value at the last step must be what its
# definition (scenario_schema::probe()) gives from that step's frame (written
# in Float64) and log.csv: the MPS-kernel average of the particle fields,
# the top particle + l0/2, the wall force of log.csv, sum m u.n / l0 in the
# slab. A resumed run continues the files without a duplicated row. Bad probe
# tables are refused with their line.
set -euo pipefail
bin=$1
src=$2
# shellcheck source=../tools/scratch_dir.sh
source "$2/tests/tools/scratch_dir.sh"
command -v /usr/bin/python3 >/dev/null && /usr/bin/python3 -c "import numpy" 2>/dev/null ||
  { echo "numpy not found: skipped"; exit 77; }
cp "$src/examples/hydrostatic_2d.toml" column.toml
cat >>column.toml <<'TOML'

[solver]
scheme = "consistent"

[[probes]]
name = "mid"
type = "point"
position = [0.1, 0.2]
fields = ["pressure", "velocity", "number_density"]

[[probes]]
name = "axis"
type = "line"
position = [0.1, 0.02]
end = [0.1, 0.38]
points = 10

[[probes]]
name = "level"
type = "surface_height"
position = [0.1, 0.0]

[[probes]]
name = "floor"
type = "body_force"
body = "tank"

[[probes]]
name = "gate"
type = "flux"
position = [0.1, 0.2]
normal = [0, 2]
TOML
run=(--set simulation.end_time=0.02 --set output.precision=float64 --set output.frame_interval=0.02 --quiet)
"$bin" run column.toml --out out "${run[@]}" >/dev/null || fail "run with probes: exit $?"
for p in mid axis level floor gate; do
  [[ -s out/probes/$p.csv && -s out/probes/$p.svg ]] || fail "probe $p: no CSV or plot"
  [[ $(wc -l <out/probes/$p.csv) -eq $(wc -l <out/log.csv) ]] || fail "probe $p: not one row per log row"
done
head -1 out/probes/mid.csv | grep -q "^time \[s\],pressure \[Pa\],velocity_x \[m/s\],velocity_y \[m/s\],number_density \[-\]$" ||
  fail "mid.csv header: $(head -1 out/probes/mid.csv)"
head -1 out/probes/gate.csv | grep -q "mass_flow \[kg/(s\*m)\],volume_flow \[m^2/s\]" || fail "gate.csv header"

/usr/bin/python3 - "$src" <<'PY' || fail "probe values against their definitions"
import csv, glob, importlib.util, sys
import numpy as np
spec = importlib.util.spec_from_file_location("frames", sys.argv[1] + "/python/mpsoil/frames.py")
frames = importlib.util.module_from_spec(spec); spec.loader.exec_module(frames)
f = frames.read_frame(sorted(glob.glob("out/frames/*.vtu"))[-1])
def last(name):
    rows = list(csv.reader(open("out/probes/%s.csv" % name)))
    return rows[0], [float(v) for v in rows[-1]]
_, mid = last("mid")
assert abs(mid[0] - f["time"]) < 1e-12, (mid[0], f["time"])
fluid = f["role"] == 0
x = f["points"][fluid][:, :2]; l0 = 0.01; re = 2.1 * l0
def kernel_average(at, values):
    r = np.linalg.norm(x - np.asarray(at), axis=1)
    near = r < re
    w = re / np.maximum(r[near], 0.1 * l0) - 1.0
    return (w[:, None] * values[fluid][near].reshape(near.sum(), -1)).sum(0) / w.sum()
want = np.concatenate([kernel_average([0.1, 0.2], f["pressure"]), kernel_average([0.1, 0.2], f["velocity"][:, :2]),
                       kernel_average([0.1, 0.2], f["number_density"])])
assert np.allclose(mid[1:], want, rtol=1e-9, atol=1e-12), (mid[1:], want)
head, axis = last("axis")
for q in range(10):
    y = 0.02 + 0.36 * q / 9
    got = axis[1 + 3 * q]
    assert abs(got - kernel_average([0.1, y], f["pressure"])[0]) < 1e-9 * max(1.0, abs(got)), (q, got)
_, level = last("level")
column = np.abs(x[:, 0] - 0.1) < l0
assert abs(level[1] - (x[column, 1].max() + l0 / 2)) < 1e-12, level
fh, floor = last("floor")
log = list(csv.DictReader(open("out/log.csv")))[-1]
assert abs(floor[2] - float(log["tank_force_y_pressure [N/m]"])) < 1e-9 * abs(floor[2]), (floor, log)
assert abs(floor[6] - floor[2] - floor[4]) < 1e-9 * abs(floor[6])
_, gate = last("gate")
slab = np.abs(x[:, 1] - 0.2) < l0 / 2
vol = (l0 * l0 * f["velocity"][fluid][slab][:, 1] / l0).sum()
assert abs(gate[2] - vol) < 1e-12 + 1e-9 * abs(vol) and abs(gate[1] - 1000 * vol) < 1e-9 + 1e-9 * abs(gate[1]), (gate, vol)
print("probes: p(0.1, 0.2) = %.1f Pa (rho g h = %.1f), surface %.4f m, floor %.1f N/m, flow %.3g kg/(s m)" %
      (mid[1], 1000 * 9.81 * 0.2, level[1], floor[6], gate[1]))
PY

# Resumed: the files go on from the checkpoint's row, none twice.
"$bin" run column.toml --out killed "${run[@]}" --set simulation.end_time=0.04 --checkpoint-steps 10 >/dev/null &
pid=$!
for _ in $(seq 1 200); do [[ -n $(ls killed/checkpoints 2>/dev/null) ]] && break; sleep 0.05; done
kill -INT $pid 2>/dev/null || true
wait $pid || true
if [[ -d killed/checkpoints && -n $(ls killed/checkpoints) ]]; then
  "$bin" run --resume killed --quiet >/dev/null || fail "resume: exit $?"
  [[ $(wc -l <killed/probes/mid.csv) -eq $(wc -l <killed/log.csv) ]] || fail "resumed probe: rows differ from log.csv"
  python3 -c "
import csv
t = [float(r[0]) for r in list(csv.reader(open('killed/probes/mid.csv')))[1:]]
assert all(b > a for a, b in zip(t, t[1:])), 'a time repeats'
" || fail "resumed probe file"
fi

# Bad probe tables: exit 2, the line and what is wrong.
bad() {
  cp "$src/examples/hydrostatic_2d.toml" bad.toml
  printf '\n[[probes]]\n%s\n' "$1" >>bad.toml
  set +e
  "$bin" check bad.toml >bad.out 2>&1
  local rc=$?
  set -e
  [[ $rc -eq 2 ]] || fail "$2: exit $rc"
  grep -q "$2" bad.out || fail "message lacks '$2': $(cat bad.out)"
}
bad 'name = "p"
type = "point"' "needs 'position'"
bad 'name = "f"
type = "body_force"
body = "tanks"' "did you mean 'tank'"
bad 'name = "s"
type = "surface_height"
position = [0.1, 0]
points = 3' "'points' is not used"
bad 'name = "q"
type = "pont"
position = [0.1, 0]' "allowed"
bad 'name = "g"
type = "flux"
position = [0.1, 0.2]
normal = [0, 0]' "must not be zero"
echo "probes passed"
