#!/usr/bin/env bash
# Whether two mpsoil binaries give bit-for-bit the same results: runs seven
# short cases with each (the 2-D dam break at 6.25 mm to 0.2 s, and at
# 3.125 mm to 0.05 s, where the pressure solve takes AMG; the periodic
# Poiseuille channel to 0.05 s; the 3-D dam break at 12 mm to 0.1 s; the 2-D
# dam break on soil to 0.1 s: the classic scheme in 2-D and 3-D, periodic
# axes, walls and a Bingham soil; the 2-D jet to 0.3 s: an inlet and an
# outlet; the 2-D droplet to 0.05 s: the consistent scheme with surface
# tension) and compares every frame with cmp and every
# log.csv column except the timings. For changes that claim to leave the
# results alone (a speed-up that keeps the order of every sum), so that
# docs/VERIFICATION.md still holds.
#   scripts/bitwise-check.sh OLD_BIN NEW_BIN
# Exit 0: all the same; 1: something differs (listed); 2: bad use or a run failed.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ $# -ne 2 ]]; then
  echo "usage: $0 OLD_BIN NEW_BIN (two mpsoil binaries)" >&2
  exit 2
fi
for b in "$@"; do [[ -x "$b" ]] || { echo "bitwise-check.sh: $b is not an executable" >&2; exit 2; }; done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cases=(
  "dam_break_2d examples/dam_break_2d.toml --set simulation.particle_spacing=6.25mm --set simulation.end_time=0.2s"
  "dam_break_2d_amg examples/dam_break_2d.toml --set simulation.particle_spacing=3.125mm --set simulation.end_time=0.05s --set output.frame_interval=0.01s"
  "poiseuille_2d examples/poiseuille_2d.toml --set simulation.end_time=0.05s"
  "dam_break_3d examples/dam_break_3d.toml --set simulation.particle_spacing=12mm --set simulation.end_time=0.1s"
  "dam_break_on_soil_2d examples/dam_break_on_soil_2d.toml --set simulation.end_time=0.1s"
  "jet_2d examples/jet_2d.toml --set simulation.end_time=0.3s"
  "droplet_2d examples/droplet_2d.toml --set simulation.end_time=0.05s"
)
run_case() {  # binary tag case-line
  local bin="$1" tag="$2" name args
  read -r name args <<< "$3"
  # shellcheck disable=SC2086  # the case's arguments split on purpose
  if ! "$bin" run $args --out "$work/$tag/$name" --quiet > "$work/$tag.$name.log" 2>&1; then
    echo "bitwise-check.sh: $bin failed on $name:" >&2
    tail -5 "$work/$tag.$name.log" >&2
    return 1
  fi
}
status=0
for c in "${cases[@]}"; do
  # The two binaries side by side, one a core.
  run_case "$1" old "$c" & pid=$!
  run_case "$2" new "$c" || status=2
  wait "$pid" || status=2
done
[[ $status -eq 0 ]] || exit 2
differ=0
for c in "${cases[@]}"; do
  name=${c%% *}
  a="$work/old/$name" b="$work/new/$name"
  frames=0 bad=0
  for f in "$a"/frames/*; do
    frames=$((frames + 1))
    cmp -s "$f" "$b/frames/$(basename "$f")" || bad=$((bad + 1))
  done
  [[ $(ls "$a/frames" | wc -l) -eq $(ls "$b/frames" | wc -l) ]] || bad=$((bad + 1))
  log=$(/usr/bin/python3 - "$a/log.csv" "$b/log.csv" <<'PY'
import csv, sys
old = list(csv.DictReader(open(sys.argv[1])))
new = list(csv.DictReader(open(sys.argv[2])))
keys = [k for k in old[0] if not k.startswith(("t_", "wall_time"))] if old else []
diff = [(i, k) for i, (x, y) in enumerate(zip(old, new)) for k in keys if x[k] != y.get(k)]
if len(old) != len(new):
    print(f"{len(old)} against {len(new)} rows")
elif diff:
    print(f"{len(diff)} values differ, first at row {diff[0][0]}, column {diff[0][1]}")
else:
    print("same")
PY
)
  echo "$name: $frames frames, $bad differ; log.csv (timings aside): $log"
  [[ $bad -eq 0 && $log == same ]] || differ=1
done
exit $differ
