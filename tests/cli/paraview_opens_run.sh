#!/usr/bin/env bash
# A real run's output opens in ParaView's own reader with the right particle
# count, arrays and times. Our own parser does not count as proof.
set -euo pipefail
bin=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$bin" run "$src/examples/tank_2d.toml" --set simulation.end_time=0.02 --out "$tmp/run" --quiet
n=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['particles_total'])" "$tmp/run/run.json")
/usr/bin/python3 "$src/tests/tools/check_pvd.py" "$tmp/run/particles.pvd" --points "$n" \
  --arrays velocity,pressure,number_density,material,role,id --components velocity=3 --min-frames 2
