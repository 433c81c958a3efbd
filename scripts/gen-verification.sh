#!/usr/bin/env bash
# Runs the verification tests (release build) and regenerates
# docs/VERIFICATION.md from the records they write.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh --with-tests
[[ -f build/release/build.ninja ]] || cmake --preset release >/dev/null
cmake --build --preset release
rm -rf build/release/verification
ctest --preset release -j "$(nproc)"
/usr/bin/python3 scripts/gen-verification.py build/release/verification docs/VERIFICATION.md
