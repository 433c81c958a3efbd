#!/usr/bin/env bash
# ./run.sh [ARGS]: installs what is missing, builds the release preset
# incrementally and runs `mpsoil ARGS`. With no arguments mpsoil runs its
# built-in default case.
set -euo pipefail
cd "$(dirname "$0")"
./scripts/install-deps.sh
if [[ ! -f build/release/build.ninja ]]; then
  cmake --preset release >/dev/null
fi
cmake --build --preset release --target mpsoil >/dev/null
exec ./build/release/bin/mpsoil "$@"
