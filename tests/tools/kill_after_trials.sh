# Sourced by the study tests: kill_after_trials JOURNAL N PID waits until the
# journal holds N finished trials (plus its header line), then kills PID with
# SIGKILL, as a crash or an OOM kill would; fails if PID ended first.
kill_after_trials() {
  local journal=$1 count=$2 pid=$3
  for _ in $(seq 1 1200); do
    [[ -f $journal && $(wc -l <"$journal") -ge $((count + 1)) ]] && break
    sleep 0.05
  done
  kill -9 "$pid" 2>/dev/null || { echo "FAIL: the study finished before it could be killed" >&2; return 1; }
  wait "$pid" 2>/dev/null || true
}
