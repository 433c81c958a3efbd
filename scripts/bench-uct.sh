#!/usr/bin/env bash
# Whole-run benchmark of the UCT (issue 4 item 8): runs `mpsoil uct` with the
# given arguments (default: the paper's 3 mm test) and prints wall time,
# steps, solver iterations and the time split per phase from log.csv.
#   scripts/bench-uct.sh [--threads N] [--set k=v ...]
set -euo pipefail
cd "$(dirname "$0")/.."
[[ -x build/release/bin/mpsoil ]] || { echo "build first: cmake --preset release && cmake --build build/release" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
start=$(date +%s.%N)
build/release/bin/mpsoil uct --out "$out/run" --quiet "$@"
end=$(date +%s.%N)
/usr/bin/python3 - "$out/run" "$start" "$end" <<'PY'
import csv, json, sys
run, start, end = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
rows = list(csv.DictReader(open(f"{run}/log.csv")))
def col(name):
    key = next(k for k in rows[0] if k.split(" [")[0] == name)
    return [float(r[key]) for r in rows[1:]]
summary = json.load(open(f"{run}/summary.json"))
phases = {p: sum(col(p)) for p in ["t_neighbors", "t_viscosity", "t_pressure_assembly", "t_pressure_solve", "t_other"]}
total = sum(phases.values())
print(f"wall time (process) {end - start:.2f} s, in steps {total:.2f} s, steps {summary['steps']}, "
      f"q_u {summary['qu_Pa'] / 1e3:.2f} kPa at {100 * summary['strain_at_qu']:.2f} %")
its = col("viscosity_iterations")
print(f"velocity CG iterations per step: mean {sum(its) / len(its):.1f}, max {max(its):.0f}; "
      f"pressure updates per step: mean {sum(col('pressure_iterations')) / len(its):.2f}")
for p, t in phases.items():
    print(f"  {p:20s} {t:8.2f} s  {100 * t / total:5.1f} %")
PY
