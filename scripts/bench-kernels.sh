#!/usr/bin/env bash
# Builds the release preset and runs the kernel benchmarks
# (bench/bench_kernels.cpp: neighbour search and MPS operators, 3-D jittered
# lattice, 1e4 / 1e5 / 1e6 particles, R = 2.1 l0) twice: with
# OMP_NUM_THREADS threads (default: nproc) and with 1 thread, then prints the
# speed-up. The figures in docs/PERFORMANCE.md come from this script.
#
# Usage: scripts/bench-kernels.sh [google-benchmark flags...]
#   e.g. scripts/bench-kernels.sh --benchmark_filter='/1000000'
# Each benchmark runs BENCH_REPETITIONS times (default 5) and the tables show
# the mean, median, standard deviation and minimum; the speed-up uses the
# minimum (other processes only ever add time).
# Environment: OMP_NUM_THREADS (threads of the first run), BUILD_DIR (use
# this build folder instead of the preset's build/release), BENCH_WAIT_IDLE
# (seconds; before each run wait up to that long for the CPUs to be >= 90 %
# idle over a 3 s sample).
#
# Timings are wall-clock. Other processes on the machine distort them badly
# with more than one thread (every OpenMP barrier waits for a thread the
# kernel has descheduled in favour of the other process), so the load and
# the idle share are printed with the figures: compare runs only when the
# machine was idle.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

if [[ -n "${BUILD_DIR:-}" ]]; then
  cmake --preset release -B "$BUILD_DIR" >/dev/null
  cmake --build "$BUILD_DIR" --target bench_kernels
else
  BUILD_DIR=build/release
  cmake --preset release >/dev/null
  cmake --build --preset release --target bench_kernels
fi
bench="$BUILD_DIR/bin/bench_kernels"

threads="${OMP_NUM_THREADS:-$(nproc)}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

echo "== machine"
echo "cpu:     $(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1)"
echo "cores:   $(nproc) (online CPUs)"
echo "date:    $(date -u +%Y-%m-%dT%H:%M:%SZ)"
echo "commit:  $(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet 2>/dev/null || echo ' (uncommitted changes)')"
echo "load:    $(cut -d' ' -f1-3 /proc/loadavg) (1/5/15 min, before the runs)"
echo

# Share of idle CPU time over a 3 s sample, in percent.
idle_share() {
  local a b c d e f g h t1 i1 t2 i2
  read -r _ a b c d e f g h _ </proc/stat; t1=$((a + b + c + d + e + f + g + h)); i1=$((d + e))
  sleep 3
  read -r _ a b c d e f g h _ </proc/stat; t2=$((a + b + c + d + e + f + g + h)); i2=$((d + e))
  echo $((100 * (i2 - i1) / (t2 - t1)))
}

wait_idle() {
  local limit="${BENCH_WAIT_IDLE:-0}" start idle
  start=$(date +%s)
  while :; do
    idle=$(idle_share)
    if ((idle >= 90)) || (($(date +%s) - start >= limit)); then break; fi
  done
  echo "idle:    ${idle} % of the CPUs over 3 s before the run"
}

run() {
  local n="$1" tag="$2"
  shift 2
  wait_idle
  echo "== OMP_NUM_THREADS=$n"
  OMP_NUM_THREADS="$n" OMP_PROC_BIND=false "$bench" --benchmark_out="$out/$tag.json" --benchmark_out_format=json \
    --benchmark_repetitions="${BENCH_REPETITIONS:-5}" --benchmark_report_aggregates_only=true "$@"
  echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo
}
run "$threads" multi "$@"
if [[ "$threads" != 1 ]]; then
  run 1 single "$@"
  if command -v python3 >/dev/null; then
    echo "== speed-up, $threads threads vs 1 (wall time)"
    python3 - "$out/single.json" "$out/multi.json" <<'PY'
import json, sys
def load(p):
    # The minimum aggregate where repetitions ran, the single run otherwise.
    rows = json.load(open(p))["benchmarks"]
    mins = {b["run_name"]: b for b in rows if b.get("aggregate_name") == "min"}
    return mins or {b["name"]: b for b in rows if b.get("run_type", "iteration") == "iteration"}
one, many = load(sys.argv[1]), load(sys.argv[2])
print(f"{'benchmark (fastest repetition)':<44} {'1 thread [ms]':>14} {'N threads [ms]':>15} {'speed-up':>9}")
for name, b in one.items():
    if name in many:
        t1, tn = b["real_time"], many[name]["real_time"]
        print(f"{name:<44} {t1:>14.2f} {tn:>15.2f} {t1 / tn:>9.2f}")
PY
  fi
fi

# Peak resident memory of one process that builds grid + list for the 3-D
# Laplacian radius 3.1 l0 at 1e6 particles (the configuration that sets the
# memory per particle). It includes a second copy of the particle arrays,
# which the benchmark keeps as its source lattice (73 B/particle).
if [[ -x /usr/bin/time ]]; then
  echo
  echo "== peak memory, BM_NeighborListBuild31/1000000 alone"
  /usr/bin/time -f '%M' -o "$out/rss.txt" env OMP_NUM_THREADS="$threads" "$bench" \
    --benchmark_filter='BM_NeighborListBuild31/1000000' --benchmark_min_time=0.01 >/dev/null 2>&1
  kib=$(tail -1 "$out/rss.txt")
  echo "max RSS: ${kib} KiB = $((kib * 1024 / 1000000)) B per particle (1e6 particles)"
fi
