#!/usr/bin/env bash
# Runs the libFuzzer targets of fuzz/ (built by the `fuzz` preset, clang 14
# with ASan + UBSan). Every command runs under `nice -n 19`.
#
#   scripts/fuzz.sh build                 configure and build build/fuzz
#   scripts/fuzz.sh run TARGET [SECONDS]  fuzz TARGET (units, scenario, uct, stl, curve; default 600 s),
#                                         starting from fuzz/corpus/TARGET; new inputs go to
#                                         build/fuzz/corpus/TARGET, crashes to build/fuzz/artifacts/TARGET
#   scripts/fuzz.sh merge TARGET          minimise fuzz/corpus/TARGET + build/fuzz/corpus/TARGET
#                                         into fuzz/corpus/TARGET (libFuzzer -merge=1, by edges)
#   scripts/fuzz.sh smoke [SECONDS]       every target for SECONDS (default 10) on a scratch copy
#                                         of its corpus; exit 77 (skipped) when build/fuzz is missing
#                                         (a target missing from an older build/fuzz is skipped)
#   scripts/fuzz.sh replay TARGET FILE... run inputs once (a crash reproducer, say)
#
# A crash, a leak, UB, a timeout (-timeout, 10 s per input) or more than
# 2 GB of memory for one input stops the run with an artifact; copy it into
# fuzz/regressions/TARGET once it is fixed, so the suite replays it.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/fuzz/bin
targets=(units scenario uct stl curve)

dict_of() {
  case $1 in
    units | stl | curve) echo "fuzz/dict/$1.dict" ;;
    *) echo fuzz/dict/toml.dict ;;
  esac
}
# Inputs longer than this are not tried: an STL of 160 binary triangles, a scenario of a few pages,
# a measured curve of some 200 rows.
max_len_of() { case $1 in units) echo 256 ;; stl) echo 8192 ;; *) echo 4096 ;; esac; }
common_flags() {
  echo "-dict=$(dict_of "$1") -max_len=$(max_len_of "$1") -timeout=10 -rss_limit_mb=2048 -print_final_stats=1"
}
check_target() {
  [[ " ${targets[*]} " == *" $1 "* ]] || { echo "fuzz.sh: unknown target '$1' (${targets[*]})" >&2; exit 2; }
  [[ -x $bin/fuzz_$1 ]] || { echo "fuzz.sh: $bin/fuzz_$1 is missing; run scripts/fuzz.sh build" >&2; exit 2; }
}
# ASan reports leaks at exit; UBSan stops at the first finding (the preset
# builds with -fno-sanitize-recover=undefined).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# The loaders do not run OpenMP regions; one thread keeps the fuzzers lean.
export OMP_NUM_THREADS=1

cmd=${1:-}
case $cmd in
  build)
    ./scripts/install-deps.sh --with-tests
    [[ -f build/fuzz/build.ninja ]] || nice -n 19 cmake --preset fuzz >/dev/null
    nice -n 19 cmake --build --preset fuzz -j "${JOBS:-2}"
    ;;
  run)
    t=${2:?target}; secs=${3:-600}; check_target "$t"
    mkdir -p "build/fuzz/corpus/$t" "build/fuzz/artifacts/$t"
    # shellcheck disable=SC2046
    nice -n 19 "$bin/fuzz_$t" $(common_flags "$t") -max_total_time="$secs" \
      -artifact_prefix="build/fuzz/artifacts/$t/" "build/fuzz/corpus/$t" "fuzz/corpus/$t"
    ;;
  merge)
    t=${2:?target}; check_target "$t"
    mkdir -p "build/fuzz/corpus/$t" "fuzz/corpus/$t"
    tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
    # shellcheck disable=SC2046
    # Edges only (-use_counters=0), not hit counts, to keep the committed
    # corpus at a few hundred files; build/fuzz/corpus keeps the rest.
    nice -n 19 "$bin/fuzz_$t" $(common_flags "$t") -use_counters=0 -merge=1 "$tmp" "fuzz/corpus/$t" \
      "build/fuzz/corpus/$t"
    rm -f "fuzz/corpus/$t"/*
    cp "$tmp"/* "fuzz/corpus/$t"/
    echo "fuzz.sh: fuzz/corpus/$t has $(find "fuzz/corpus/$t" -type f | wc -l) inputs"
    ;;
  smoke)
    secs=${2:-10}
    if [[ ! -x $bin/fuzz_units ]]; then echo "fuzz.sh smoke: no fuzz build ($bin); skipped"; exit 77; fi
    for t in "${targets[@]}"; do
      # A fuzz build from before a target was added: that target is skipped, not failed.
      if [[ ! -x $bin/fuzz_$t ]]; then
        echo "== fuzz_$t: not in $bin (built before it was added? scripts/fuzz.sh build); skipped"
        continue
      fi
      tmp=$(mktemp -d)
      cp "fuzz/corpus/$t"/* "$tmp"/ 2>/dev/null || true
      echo "== fuzz_$t, $secs s"
      # shellcheck disable=SC2046
      if ! nice -n 19 "$bin/fuzz_$t" $(common_flags "$t") -max_total_time="$secs" \
        -artifact_prefix="$tmp/" "$tmp" 2>"$tmp.log"; then
        cat "$tmp.log" >&2
        echo "FAIL: fuzz_$t found a problem; the input is in $tmp" >&2
        exit 1
      fi
      grep -E "stat::number_of_executed_units|Done" "$tmp.log" || true
      rm -rf "$tmp" "$tmp.log"
    done
    ;;
  replay)
    t=${2:?target}; shift 2; check_target "$t"
    nice -n 19 "$bin/fuzz_$t" -timeout=10 -rss_limit_mb=2048 "$@"
    ;;
  *)
    sed -n '2,18p' "$0" >&2
    exit 2
    ;;
esac
