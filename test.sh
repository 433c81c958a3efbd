#!/usr/bin/env bash
# ./test.sh: installs what is missing (including the test tools), builds the
# release preset with tests and runs the whole suite through CTest. Exits
# non-zero on any failure.
#   ./test.sh --asan      the whole suite under ASan+UBSan (build/asan)
#   ./test.sh --sanitize  the sanitizer job that .ci/run runs after ./test.sh:
#                         the GoogleTest unit tests and the fuzz corpus replay
#                         under ASan+UBSan (build/asan), without the long
#                         verification runs, the ParaView checks and the CLI
#                         tests (SANITIZE_EXCLUDE below); OpenMP at 2 threads
set -euo pipefail
cd "$(dirname "$0")"
preset=release
mode=${1:-}
case "$mode" in
  "") ;;
  --asan | --sanitize) preset=asan ;;
  *) echo "usage: ./test.sh [--asan | --sanitize]" >&2; exit 2 ;;
esac
./scripts/install-deps.sh --with-tests
if [[ ! -f build/$preset/build.ninja ]]; then
  cmake --preset "$preset" >/dev/null
fi
jobs=$(nproc)
if [[ "$mode" != --sanitize ]]; then
  cmake --build --preset "$preset" -j "$jobs"
  ctest --preset "$preset" -j "$jobs"
  exit 0
fi

# The sanitizer job: the tests labelled unit and fuzz (tests/CMakeLists.txt).
# Left out: what takes minutes under the sanitizers and adds little code the
# rest does not run (the verification program, tests/verification, is not
# even built; the UCT from meshes, frames read by ParaView in a separate
# process), the CLI scripts (label cli: they test the binary's behaviour,
# not memory) and the real libFuzzer run (clang; scripts/fuzz.sh). Here, on
# 2 shared cores: build 12 min from scratch, tests under 2 min.
SANITIZE_EXCLUDE='^(fuzz\.libfuzzer_short$|UctFromMesh\.|OutputFrames\.)'
start=$SECONDS
cmake --build --preset asan -j "$jobs" --target mpsoil_tests fuzz_units_replay fuzz_scenario_replay \
  fuzz_uct_replay fuzz_stl_replay fuzz_curve_replay
echo "test.sh --sanitize: build $((SECONDS - start)) s"
start=$SECONDS
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# The OpenMP runtime's own blocks, which it never frees (the file says why).
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan-suppressions.txt:print_suppressions=0}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
ctest --preset asan -j "$jobs" -L '^(unit|fuzz)$' -E "$SANITIZE_EXCLUDE"
echo "test.sh --sanitize: tests $((SECONDS - start)) s"
