#!/usr/bin/env bash
# Issue 40 item 6, the short version of the reliability evidence's soak run
# (scripts/reliability-evidence.sh --steps soak; the evidence run lasts 30
# minutes): the 2-D water-and-soil case runs for 80 s with its resident
# memory sampled every 5 s, and every sample after the first minute must lie within
# 5 % of it.
set -euo pipefail
bin=$1; src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
rc=0
"$src/scripts/reliability-evidence.sh" --steps soak --soak-seconds 80 --soak-interval 5 \
  --bin "$bin" --records "$tmp/records" --work "$tmp/work" --no-doc 2>"$tmp/log" || rc=$?
((rc == 0)) || { cat "$tmp/log" >&2; fail "the soak run stopped (exit $rc)"; }
python3 - "$tmp/records/soak.json" <<'PY' || { tail -20 "$tmp/log" >&2; fail "see above"; }
import json, sys
r = json.load(open(sys.argv[1]))
print(f"{len(r['samples'])} samples, reference {r['reference']['rss_kib']} kB, largest deviation "
      f"{r['max_deviation_pct']:.2f} %, ended by {r['ended_by']}")
assert r["samples_after_reference"] >= 4, r["samples_after_reference"]
assert r["within_5pct"], r["max_deviation_pct"]
PY
echo "80 s soak: resident memory flat within 5 %"
