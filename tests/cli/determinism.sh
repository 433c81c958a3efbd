#!/usr/bin/env bash
# Issue 7 item 3 (determinism): the same input and thread count give
# bitwise-identical results — uct.csv, the summary without its wall time,
# and every frame — for 1 and for 2 threads; and 1 and 2 threads give the
# same uct.csv, in 2-D and in a 3-D case large enough for the parallel
# reductions: every sum of the solvers is taken in chunks fixed by the
# vector length, not by the thread count (src/linear/kernels.hpp).
set -euo pipefail
bin=$1
# shellcheck source=../tools/scratch_dir.sh
source "$2/tests/tools/scratch_dir.sh"
strip() { grep -v '"wall_time_s"' "$1"; }
for t in 1 2; do
  for run in a b; do
    "$bin" uct --set uct.dimension=2 --set uct.duration="300 s" --out "t${t}_$run" --threads "$t" --quiet >/dev/null
  done
  cmp "t${t}_a/uct.csv" "t${t}_b/uct.csv" || fail "$t threads: uct.csv differs between two identical runs"
  diff <(strip "t${t}_a/summary.json") <(strip "t${t}_b/summary.json") >/dev/null ||
    fail "$t threads: summary.json differs between two identical runs"
  for f in "t${t}_a"/frames/*.vtu; do
    cmp "$f" "t${t}_b/frames/$(basename "$f")" || fail "$t threads: frame $(basename "$f") differs"
  done
done
cmp t1_a/uct.csv t2_a/uct.csv || fail "2-D: 1 and 2 threads give different results"
for t in 1 2; do
  "$bin" uct --set uct.particle_spacing=4mm --set uct.duration="120 s" --out "3d_t$t" --threads "$t" --quiet >/dev/null
done
cmp 3d_t1/uct.csv 3d_t2/uct.csv || fail "3-D: 1 and 2 threads give different results"
echo "identical runs are bitwise identical; 1 and 2 threads give identical results (2-D and 3-D)"
