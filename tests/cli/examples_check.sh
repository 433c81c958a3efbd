#!/usr/bin/env bash
# Every shipped example loads and validates: `mpsoil check` accepts each
# examples/*.toml and examples/*/*.toml (those with their meshes) as it is
# (exit 0, with the particle table), so an example cannot silently fall
# behind the scenario format. And the particle count estimated from the
# geometry alone, which a run too large to fit is refused by before any
# particle exists (app/resource_check), lies within 10 % of what the bodies
# made (measured: -3.1 % to +7.4 % over the examples; the +7.4 % is
# uct_from_stl/uct_meshes.toml, whose wall shells of mesh plates are taken
# from their bounding boxes).
set -uo pipefail
bin=$1; src=$2
shopt -s nullglob
examples=("$src"/examples/*.toml "$src"/examples/*/*.toml)
(( ${#examples[@]} > 0 )) || { echo "FAIL: no examples in $src/examples" >&2; exit 1; }
status=0
for f in "${examples[@]}"; do
  out=$("$bin" check "$f" 2>&1); rc=$?
  if [[ $rc != 0 ]] || ! grep -q "is valid" <<<"$out" || ! grep -qE "^  total " <<<"$out"; then
    echo "FAIL: mpsoil check ${f#"$src"/examples/} exited $rc: $out" >&2
    status=1
  elif ! pct=$(grep -oE "the bodies [0-9]+ \([-+][0-9.]+ % of" <<<"$out" | grep -oE "[-+][0-9.]+"); then
    echo "FAIL: mpsoil check ${f#"$src"/examples/} prints no geometry estimate: $out" >&2
    status=1
  elif ! awk -v p="$pct" 'BEGIN { exit !(p <= 10 && p >= -10) }'; then
    echo "FAIL: ${f#"$src"/examples/}: the geometry estimate is $pct % off the particles built" >&2
    status=1
  else
    echo "ok: ${f#"$src"/examples/} (geometry estimate $pct %)"
  fi
done
exit $status
