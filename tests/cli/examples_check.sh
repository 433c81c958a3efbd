#!/usr/bin/env bash
# Every shipped example loads and validates: `mpsoil check` accepts each
# examples/*.toml and examples/*/*.toml (those with their meshes) as it is
# (exit 0, with the particle table), so an example cannot silently fall
# behind the scenario format.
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
  else
    echo "ok: ${f#"$src"/examples/}"
  fi
done
exit $status
