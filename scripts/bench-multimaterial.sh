#!/usr/bin/env bash
# Cost of a second material and of surface tension (issue 8 item 6): runs
# the same 2-D dam break (the column of examples/dam_break_2d.toml, a = 0.25 m,
# split at mid-height into a lower and an upper body, same particles, same
# tank, same steps' worth of time) three ways and prints particle-steps/s,
# the time per step and the phase split from log.csv, then the ratios:
#   single      both halves water (one density)
#   two         the lower half a liquid of 1600 kg/m^3 (pair densities in the
#               pressure equation and gradient, wall densities from the fluid
#               beside them)                      -> two / single, target <= 1.3
#   tension     examples/droplet_2d.toml (consistent scheme: surface tension
#               needs it, and the dam break's inviscid water does not suit
#               it) at l0 = spacing / 12.5 (5,024 particles at the default): the
#               step against the same step less its t_surface_tension
#               phase, target <= 1.2. (Switching the tension off changes
#               the flow: a droplet without it has no load, and its step
#               costs nothing — not a comparison of the model's cost.)
# The ratios are of the time per step spent in the steps (set-up and frames
# left out): the cases take different step sizes once the flows differ.
# Each case runs --repeat times (default 3, interleaved) and the fastest run
# counts; on a shared machine run it with --threads 1 (OpenMP threads that
# spin for cores others use make the figures scatter by tens of percent).
#   scripts/bench-multimaterial.sh [--spacing L0] [--end-time T] [--repeat N] [--threads N]
set -euo pipefail
cd "$(dirname "$0")/.."
[[ -x build/release/bin/mpsoil ]] || { echo "build first: cmake --preset release && cmake --build build/release" >&2; exit 2; }
spacing=3.125mm end_time=0.1s repeat=3 threads=()
while (( $# > 0 )); do
  case "$1" in
    --spacing) spacing=$2; shift 2 ;;
    --end-time) end_time=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --threads) threads=(--threads "$2"); shift 2 ;;
    *) echo "usage: $0 [--spacing L0] [--end-time T] [--repeat N] [--threads N]" >&2; exit 2 ;;
  esac
done
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

cat > "$out/case.toml" <<'TOML'
# The column of examples/dam_break_2d.toml in two bodies, lower and upper.
[simulation]
dimension = 2
particle_spacing = "25 mm"
end_time = "0.1 s"

[mps]
radius_laplacian = 3.1

[time_step]
dt_max = "1 ms"

[output]
frame_interval = "10 s"

[domain]
min = [-0.3, -0.3]
max = [1.3, 5.0]

[materials.water]
preset = "water"

[materials.heavy]
model = "newtonian"
density = "1600 kg/m^3"
viscosity = "1 mPa*s"
surface_tension = "0.1 N/m"

[[bodies]]
name = "lower"
role = "fluid"
material = "water"
shape = "box"
min = [0.0, 0.0]
max = [0.25, 0.25]

[[bodies]]
name = "upper"
role = "fluid"
material = "water"
shape = "box"
min = [0.0, 0.25]
max = [0.25, 0.5]

[[bodies]]
name = "tank"
role = "fixed_wall"
material = "water"
shape = "box"
wall = "container"
open_faces = ["+y"]
min = [0.0, 0.0]
max = [1.0, 1.6]
TOML

common=(--set simulation.particle_spacing="$spacing" --set simulation.end_time="$end_time" "${threads[@]}" --quiet --force)
declare -A extra=(
  [single]=""
  [two]="--set bodies.lower.material=heavy"
  [tension]=""
)
droplet_spacing=$(/usr/bin/python3 -c "import sys; s=sys.argv[1]; v=float(s.rstrip('mm')) if s.endswith('mm') else float(s)*1e3; print(f'{v / 12.5}mm')" "$spacing")
droplet=(examples/droplet_2d.toml --set simulation.particle_spacing="$droplet_spacing" --set simulation.end_time=0.05
         "${threads[@]}" --quiet --force)
# Interleaved (single, two, tension, single, ...), so that a change in the
# machine's load falls on every case alike.
for ((r = 1; r <= repeat; ++r)); do
  for name in single two tension; do
    if [[ $name == tension ]]; then
      # shellcheck disable=SC2086
      build/release/bin/mpsoil run "${droplet[@]}" ${extra[$name]} --out "$out/$name.$r"
    else
      # shellcheck disable=SC2086
      build/release/bin/mpsoil run "$out/case.toml" "${common[@]}" ${extra[$name]} --out "$out/$name.$r"
    fi
  done
done

/usr/bin/python3 - "$out" "$repeat" <<'PY'
import csv, json, sys
out, repeat = sys.argv[1], int(sys.argv[2])
PHASES = ["t_neighbors", "t_viscosity", "t_pressure_assembly", "t_pressure_solve", "t_surface_tension", "t_other"]

def load(run):
    info = json.load(open(f"{run}/run.json"))
    rows = list(csv.DictReader(open(f"{run}/log.csv")))[1:]  # row 0 is t = 0, before any step
    keys = {k.split(" [")[0]: k for k in rows[0]}
    col = lambda name: [float(r[keys[name]]) for r in rows] if name in keys else [0.0] * len(rows)
    phases = {p: sum(col(p)) for p in PHASES}
    its = col("pressure_iterations")
    return dict(n=info["particles_total"], threads=info["threads"], steps=len(rows), phases=phases,
                in_steps=sum(phases.values()), its=sum(its) / len(its))

best = {}
for name in ["single", "two", "tension"]:
    runs = [load(f"{out}/{name}.{r}") for r in range(1, repeat + 1)]
    best[name] = min(runs, key=lambda c: c["in_steps"] / c["steps"])
labels = {"single": "one material (water)", "two": "two materials (lower half 1600 kg/m^3)",
          "tension": "droplet, consistent scheme + surface tension"}
for name, c in best.items():
    per_step = c["in_steps"] / c["steps"]
    print(f"{labels[name]}: {c['n']} particles, {c['steps']} steps, threads {c['threads']}: "
          f"{1e3 * per_step:.2f} ms/step, {c['n'] / per_step:.3g} particle-steps/s in steps; "
          f"pressure CG iterations per step {c['its']:.1f}")
    for p, t in c["phases"].items():
        if t > 0 or p != "t_surface_tension":
            print(f"  {p:20s} {t:8.3f} s  {100 * t / c['in_steps']:5.1f} %")
cost = {k: c["in_steps"] / c["steps"] for k, c in best.items()}
print(f"multi-material step cost ratio  two/single     = {cost['two'] / cost['single']:.3f}  (target <= 1.3)")
st = best["tension"]["phases"]["t_surface_tension"]
with_st = best["tension"]["in_steps"]
print(f"surface-tension step cost ratio (step / step less t_surface_tension) = {with_st / (with_st - st):.3f}  "
      f"(target <= 1.2; t_surface_tension {1e3 * st / best['tension']['steps']:.2f} ms/step)")
if best["two"]["steps"] != best["single"]["steps"]:
    print(f"(step counts differ: single {best['single']['steps']}, two {best['two']['steps']}; the ratio is per step)")
PY
