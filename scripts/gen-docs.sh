#!/usr/bin/env bash
# Regenerates the parts of docs/ that come from the code's declarations.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${MPSOIL_BIN:-build/release/bin/mpsoil}
[[ -x $bin ]] || { cmake --preset release >/dev/null && cmake --build --preset release --target mpsoil >/dev/null; }
"$bin" docs scenario > docs/scenario.md
echo "wrote docs/scenario.md"
