#!/usr/bin/env bash
# ./test.sh: installs what is missing (including the test tools), builds the
# release preset with tests and runs the whole suite through CTest. Exits
# non-zero on any failure. `./test.sh --asan` runs it under ASan+UBSan.
set -euo pipefail
cd "$(dirname "$0")"
preset=release
[[ "${1:-}" == "--asan" ]] && preset=asan
./scripts/install-deps.sh --with-tests
if [[ ! -f build/$preset/build.ninja ]]; then
  cmake --preset "$preset" >/dev/null
fi
jobs=$(nproc)
cmake --build --preset "$preset" -j "$jobs"
ctest --preset "$preset" -j "$jobs"
