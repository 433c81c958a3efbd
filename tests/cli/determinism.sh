#!/usr/bin/env bash
# Issue 7 item 3 (determinism): the same input and thread count give
# bitwise-identical results — uct.csv, the summary without its wall time,
# and every frame — for 1 and for 2 threads. Across thread counts the
# results may differ in the last bits (OpenMP reductions add partial sums in
# another order); the size of that difference is printed, not asserted.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }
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
python3 -c "
import json
a = json.load(open('t1_a/summary.json'))['qu_Pa']; b = json.load(open('t2_a/summary.json'))['qu_Pa']
print('identical runs are bitwise identical; 1 vs 2 threads: q_u %.17g vs %.17g (relative %.2e)' % (a, b, abs(a - b) / a))
"
