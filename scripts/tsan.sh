#!/usr/bin/env bash
# ThreadSanitizer on the OpenMP parts: builds the `tsan` preset (clang 14,
# LLVM's libomp; build/tsan) and runs the OpenMP-heavy unit tests under it
# (neighbour search, MPS operators, linear solvers, geometry fill, the mesh
# inside test, wall patches, solver smoke, the solve's team barrier). Exit
# code 0: no race reported; 66: TSan found one (each report printed with both
# stacks).
#
# TSan understands OpenMP's synchronisation only through libarcher, the OMPT
# tool of libomp-14-dev, which libomp loads when the program runs under TSan
# (OMP_TOOL_LIBRARIES names it here to be sure); libomp itself is not built
# with TSan, so ignore_noninstrumented_modules=1 keeps TSan out of its
# internals, as Archer asks. GCC's libgomp has neither, and reports races in
# race-free OpenMP code (a reduction), hence clang. A canary
# (tests/tools/tsan_canary.cpp) checks first that a real race is reported and
# a reduction is not.
#
#   scripts/tsan.sh                             the default set at OMP_NUM_THREADS=4
#   TSAN_FILTER='LinearPcg.*' scripts/tsan.sh   another gtest filter
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh --with-tests
archer=/usr/lib/llvm-14/lib/libarcher.so
[[ -f $archer ]] || { echo "tsan.sh: $archer is missing (libomp-14-dev)" >&2; exit 2; }
[[ -f build/tsan/build.ninja ]] || nice -n 19 cmake --preset tsan >/dev/null
nice -n 19 cmake --build --preset tsan -j "${JOBS:-2}"

export OMP_TOOL_LIBRARIES=$archer
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=0 second_deadlock_stack=1 ignore_noninstrumented_modules=1}
# More threads than the 2 cores interleave the threads more.
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-4}

canary=build/tsan/canary
mkdir -p "$canary"
for v in race clean; do
  nice -n 19 clang++-14 -fsanitize=thread -fopenmp=libomp -g -O1 $([[ $v == race ]] && echo -DRACE) \
    tests/tools/tsan_canary.cpp -o "$canary/$v"
done
if "$canary/race" >"$canary/race.log" 2>&1 || ! grep -q "WARNING: ThreadSanitizer: data race" "$canary/race.log"; then
  echo "tsan.sh: TSan did not report the canary's race; this toolchain cannot check races" >&2
  exit 2
fi
if ! "$canary/clean" >"$canary/clean.log" 2>&1; then
  cat "$canary/clean.log" >&2
  echo "tsan.sh: TSan reports a race in an OpenMP reduction: libarcher is not working" >&2
  exit 2
fi
echo "tsan.sh: canary ok (a race is reported, a reduction is not)"

default_filter='NeighborSearch.*:MpsKernel.*:MpsLattice.*:MpsOperators.*:Linear*:GeometryFill.*:MeshInside.*'
default_filter+=':MeshBodies.*:SolverSmoke.*:WallPatches.*:ParticleSet.*:PairGeometry.*:WorkSplit.*:TeamBarrier.*'
exec nice -n 19 build/tsan/bin/mpsoil_tests --gtest_filter="${TSAN_FILTER:-$default_filter}"
