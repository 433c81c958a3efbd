#!/usr/bin/env bash
# The consistent scheme's pressure update with and without the inertial
# Schur complement (solver/consistent/inertial_schur.hpp): water columns at
# rest (examples/hydrostatic_2d.toml, hydrostatic_3d.toml) started from the
# lattice, a few steps each, consistent.inertial_pressure = true / false.
# Prints per case: pressure updates per step (mean, max), CG iterations per
# step, whether every step converged, wall time and peak RSS.
#   scripts/bench-inertial-pressure.sh [--threads N]
set -euo pipefail
cd "$(dirname "$0")/.."
[[ -x build/release/bin/mpsoil ]] || { echo "build first: cmake --preset release && cmake --build build/release" >&2; exit 2; }
threads=${2:-2}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '| case | inertial_pressure | pressure updates / step (mean, max) | CG iterations / step | every step converged | wall time | peak RSS |\n|---|---|---|---|---|---|---|\n'
run_case() {  # name file spacing end_time
  for inertial in true false; do
    local dir="$out/$1-$inertial" status
    start=$(date +%s.%N)
    # on_failure = continue: the run without the correction goes on past the
    # steps it cannot converge, so both are timed over the same steps.
    /usr/bin/time -f "%M" -o "$dir.rss" build/release/bin/mpsoil run "examples/$2" --threads "$threads" \
      --set solver.scheme=consistent --set "consistent.inertial_pressure=$inertial" \
      --set pressure.on_failure=continue --set "simulation.particle_spacing=$3" \
      --set "simulation.end_time=$4" --out "$dir" --quiet || true
    end=$(date +%s.%N)
    /usr/bin/python3 - "$dir/log.csv" "$1" "$inertial" "$start" "$end" "$(cat "$dir.rss")" "${5:-40}" <<'PY'
import csv, sys
log, name, inertial, start, end, rss, limit = sys.argv[1:8]
rows = [r for r in csv.DictReader(open(log)) if int(r["step [-]"]) > 0]
p = [int(r["pressure_iterations [-]"]) for r in rows]
v = [int(r["viscosity_iterations [-]"]) for r in rows]
conv = all(float(r["pressure_residual [-]"]) <= 1e-3 for r in rows)
print(f"| {name}, {len(rows)} steps | {inertial} | {sum(p)/len(p):.1f}, {max(p)} | {sum(v)/len(v):.0f} | "
      f"{'yes' if conv else 'no'} | {float(end)-float(start):.1f} s | {int(rss)/1024:.1f} MiB |")
PY
  done
}
run_case "2-D column, l0 = 10 mm, 800 fluid" hydrostatic_2d.toml "10 mm" "50 ms"
run_case "2-D column, l0 = 2.5 mm, 12,800 fluid" hydrostatic_2d.toml "2.5 mm" "10 ms"
run_case "3-D column, l0 = 5 mm, 16,000 fluid" hydrostatic_3d.toml "5 mm" "10 ms"
