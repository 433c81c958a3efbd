#!/usr/bin/env bash
# Runs the verification tests (release build) and regenerates
# docs/VERIFICATION.md from the records they write (and the UCT study
# records of scripts/uct-studies.sh where present).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh --with-tests
[[ -f build/release/build.ninja ]] || cmake --preset release >/dev/null
cmake --build --preset release
rm -rf build/release/verification
ctest --preset release -j "$(nproc)"
# The studies (scripts/uct-studies.sh, scripts/calibration-studies.sh,
# scripts/dam-break-front-study.sh, scripts/dam-break-lobovsky-study.sh;
# minutes each) are included when their records exist; they are not rerun
# here.
# A case of the document whose record is not there (a study not rerun)
# keeps its section as it was.
/usr/bin/python3 scripts/gen-verification.py --keep-from docs/VERIFICATION.md build/release/verification \
  build/release/studies docs/VERIFICATION.md
