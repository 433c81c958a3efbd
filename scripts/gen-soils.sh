#!/usr/bin/env bash
# Fits the material library's benchmark soils and checks them at half the
# particle size, then writes docs/soils.md (scripts/gen-soils.py). About
# 40 min on 2 cores; outputs in out/soils/.
#   scripts/gen-soils.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${MPSOIL_BIN:-build/release/bin/mpsoil}
out=out/soils
mkdir -p "$out"
args=()
# name, label, the UCT's end strain and step (as in the calibration file)
for soil in "aomori_silt:Aomori silt:8%:4.8s" "yamagata_sand:Yamagata sand:2%:1.2s"; do
  IFS=: read -r name label end dt <<<"$soil"
  "$bin" calibrate "examples/calibrate_$name.toml" --out "$out/$name" --force --quiet
  for l0 in 3 1.5; do
    "$bin" uct --set uct.material="$name" --set uct.particle_spacing="${l0}mm" --set uct.end_strain="$end" \
      --set time_step.dt_max="$dt" -o "$out/${name}_$l0" --force --quiet
  done
  args+=("$name" "$label" "$out/$name" "$out/${name}_3" "$out/${name}_1.5")
done
python3 scripts/gen-soils.py docs/soils.md "${args[@]}"
echo "wrote docs/soils.md"
