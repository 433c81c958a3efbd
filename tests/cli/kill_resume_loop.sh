#!/usr/bin/env bash
# Issue 40 item 4, the short version of the reliability evidence's kill loop
# (scripts/reliability-evidence.sh --steps kill; the evidence run makes 100
# kills): a 2-D UCT of 1200 steps is SIGKILLed 10 times at random moments
# and resumed with `mpsoil uct --resume` each time; every run that finishes
# must be bitwise identical to an uninterrupted one (uct.csv, summary.json
# less its wall time, particles.pvd, frames). The seed of the kill moments
# is printed, so that a failure can be replayed with --kill-seed.
set -euo pipefail
bin=$1; src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
seed=$((RANDOM))
echo "kill moments: --kill-seed $seed"
rc=0
"$src/scripts/reliability-evidence.sh" --steps kill --kills 10 --kill-seed "$seed" --kill-threads 1 \
  --bin "$bin" --records "$tmp/records" --work "$tmp/work" --no-doc 2>"$tmp/log" || rc=$?
((rc == 0)) || { cat "$tmp/log" >&2; fail "the kill loop stopped (exit $rc)"; }
# A run that differs is kept as work/kill/differing_run_N: show how, before
# the folder goes (a failure seen once under a loaded ctest -j2, not again in
# 16 loops alone: its summary.json differed, its uct.csv and frames did not).
show_differences() {
  local d
  for d in "$tmp"/work/kill/differing_run_*; do
    [[ -d $d ]] || continue
    echo "--- $d against the uninterrupted run:" >&2
    diff <(grep -v '"wall_time_s"' "$tmp/work/kill/ref/summary.json") \
      <(grep -v '"wall_time_s"' "$d/summary.json" 2>&1) >&2 || true
    ls -la "$d" >&2 || true
  done
}
python3 - "$tmp/records/kill_resume.json" <<'PY' || { tail -20 "$tmp/log" >&2; show_differences; fail "see above"; }
import json, sys
r = json.load(open(sys.argv[1]))
print(f"{r['kills_done']} kills ({r['kills_before_first_checkpoint']} before the first checkpoint), "
      f"{r['runs_completed']} runs finished, {r['runs_identical']} identical, {r['failures_count']} failures, "
      f"{r['wall_s']:.1f} s")
assert r["kills_done"] == 10, "kills: %d" % r["kills_done"]
assert r["failures_count"] == 0, r.get("failures")
assert r["runs_completed"] >= 1, "no run finished"
assert r["all_identical"], [x for x in r["runs"] if not x["identical"]]
PY
echo "10 kills, every finished run bitwise identical to the uninterrupted one"
