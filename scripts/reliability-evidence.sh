#!/usr/bin/env bash
# shellcheck disable=SC2012  # ls of folders whose files only mpsoil and libFuzzer name
# Issue 40 items 4 and 6: produces the evidence records of the reliability
# criteria, one JSON file per step in docs/reliability/, and regenerates
# docs/RELIABILITY.md from them (scripts/gen-reliability.py).
#
#   scripts/reliability-evidence.sh [--steps fuzz,soak,kill,calibrate] [options]
#
# Steps, in this order (--steps picks some; the others' records are left as they are):
#   fuzz       libFuzzer on the scenario parser, the units parser, the STL reader and the
#              measured-curve reader, one after another (scripts/fuzz.sh run TARGET SECONDS,
#              -print_final_stats=1), then scripts/fuzz.sh merge TARGET: the new inputs go into
#              the committed corpus fuzz/corpus/TARGET.                    -> fuzz.json
#   soak       a 2-D water-and-soil run (examples/dam_break_on_soil_2d.toml) for the requested
#              wall time with VmRSS (/proc/PID/status) sampled at a fixed interval. Its end time
#              is set far beyond what it reaches in that time (1000 s; it simulates some 0.04 s
#              per second on 2 cores), so one run lasts the whole soak: it is stopped with
#              SIGTERM once the time is up (it then writes a checkpoint and exits 143).
#                                                                         -> soak.json
#   kill       one UCT SIGKILLed at a random moment (uniform in [0, the uninterrupted run's wall
#              time] after each start) and resumed with `mpsoil uct --resume`, again and again
#              until the requested number of kills; whenever it finishes, its uct.csv,
#              summary.json (less wall_time_s), particles.pvd and frames are compared with cmp
#              to an uninterrupted run's, and the next kill starts a new run. A run killed
#              before its first checkpoint is restarted from scratch.    -> kill_resume.json
#   calibrate  a calibration SIGKILLed during a trial (after N finished trials, once the running
#              trial has written a checkpoint) and resumed with --resume; compared with an
#              uninterrupted calibration.                           -> calibration_resume.json
#
# Options (the defaults are the issue's figures; short values are for trying it out):
#   --steps LIST               fuzz,soak,kill,calibrate (default: all four)
#   --fuzz-seconds S           per target (600)
#   --fuzz-targets LIST        scenario,units,stl,curve
#   --no-merge                 do not merge the new inputs into fuzz/corpus (trying it out)
#   --no-build                 do not run scripts/fuzz.sh build first (it is incremental)
#   --soak-seconds S           (1800)
#   --soak-interval S          RSS sample interval (60); the reference is the first sample, taken
#                              one interval after the start
#   --soak-case FILE           (examples/dam_break_on_soil_2d.toml)
#   --soak-end-time T          simulation.end_time of the soak run ("1000 s")
#   --soak-set K=V             another --set for the soak run (repeatable)
#   --kills N                  (100)
#   --kill-seed N              seed of bash's RANDOM for the kill moments (default: from the clock)
#   --kill-window-ms MS        kill moments uniform in [0, MS] after each start or resume (default:
#                              the uninterrupted run's wall time, so most runs finish after a kill
#                              or two; a window of a few times the start-up time instead kills one
#                              UCT run all N times before it ends)
#   --kill-checkpoint-steps N  --checkpoint-steps of the UCT (5)
#   --kill-set K=V             replaces the UCT's default settings (repeatable): uct.dimension=2,
#                              uct.particle_spacing=3mm, uct.duration=600s, time_step.dt_max=0.5s
#                              (1200 steps, 2.5-4 s on 2 cores)
#   --kill-threads N           --threads of the UCT (default: mpsoil's, all cores)
#   --calib-kill-after N       finished trials before the kill (2)
#   --calib-set K=V            replaces the calibration's default settings (repeatable)
#   --bin FILE                 mpsoil binary (build/release/bin/mpsoil; not built here)
#   --records DIR              where the records go (docs/reliability)
#   --work DIR                 scratch folder (build/reliability)
#   --no-doc                   do not regenerate docs/RELIABILITY.md (it is regenerated only when
#                              the records go to docs/reliability)
#
# The full run (all defaults) takes about 80 minutes on 2 cores: fuzzing 4 x 600 s plus the merges,
# the soak 1800 s, the kills 3-6 min, the calibration under a minute. Run nothing else meanwhile:
# the soak's and the kills' timings depend on it.
{  # read whole before it runs: an edit of this file during a run cannot derail it
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
cmdline=$(printf '%q ' "$0" "$@")
cmdline=${cmdline% }

steps=fuzz,soak,kill,calibrate
fuzz_seconds=600
fuzz_targets=scenario,units,stl,curve
merge=1
build=1
soak_seconds=1800
soak_interval=60
soak_case=examples/dam_break_on_soil_2d.toml
soak_end_time="1000 s"
soak_sets=()
kills=100
kill_seed=""
kill_window_ms=""
kill_ckpt_steps=5
kill_sets=()
kill_threads=""
calib_kill_after=2
calib_sets=()
bin=build/release/bin/mpsoil
records=docs/reliability
work=build/reliability
doc=1

usage() { sed -n "3,/^set -euo/p" "$0" | sed "$ d" >&2; exit 2; }
while (($#)); do
  case $1 in
    --steps) steps=$2; shift 2 ;;
    --fuzz-seconds) fuzz_seconds=$2; shift 2 ;;
    --fuzz-targets) fuzz_targets=$2; shift 2 ;;
    --no-merge) merge=0; shift ;;
    --no-build) build=0; shift ;;
    --soak-seconds) soak_seconds=$2; shift 2 ;;
    --soak-interval) soak_interval=$2; shift 2 ;;
    --soak-case) soak_case=$2; shift 2 ;;
    --soak-end-time) soak_end_time=$2; shift 2 ;;
    --soak-set) soak_sets+=(--set "$2"); shift 2 ;;
    --kills) kills=$2; shift 2 ;;
    --kill-seed) kill_seed=$2; shift 2 ;;
    --kill-window-ms) kill_window_ms=$2; shift 2 ;;
    --kill-checkpoint-steps) kill_ckpt_steps=$2; shift 2 ;;
    --kill-set) kill_sets+=(--set "$2"); shift 2 ;;
    --kill-threads) kill_threads=$2; shift 2 ;;
    --calib-kill-after) calib_kill_after=$2; shift 2 ;;
    --calib-set) calib_sets+=(--set "$2"); shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --records) records=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --no-doc) doc=0; shift ;;
    -h | --help) usage ;;
    *) echo "reliability-evidence.sh: unknown option '$1'" >&2; usage ;;
  esac
done
for n in "$fuzz_seconds" "$soak_seconds" "$soak_interval" "$kills" "$kill_ckpt_steps" "$calib_kill_after"; do
  [[ $n =~ ^[0-9]+$ && $n -gt 0 ]] || { echo "reliability-evidence.sh: '$n' is not a positive whole number" >&2; exit 2; }
done
for s in ${steps//,/ }; do
  [[ $s =~ ^(fuzz|soak|kill|calibrate)$ ]] || { echo "reliability-evidence.sh: unknown step '$s'" >&2; exit 2; }
done
want() { [[ ,$steps, == *,$1,* ]]; }
mkdir -p "$work" "$records"
work=$(realpath "$work")
records=$(realpath "$records")
bin_src=""
if want soak || want kill || want calibrate; then
  [[ -x $bin ]] || { echo "reliability-evidence.sh: $bin is missing (cmake --preset release && cmake --build build/release)" >&2; exit 2; }
  # The steps run a copy, so that a rebuild of build/release meanwhile cannot mix two binaries.
  bin_src=$(realpath "$bin")
  mkdir -p "$work/bin"
  cp "$bin_src" "$work/bin/mpsoil.tmp" && mv "$work/bin/mpsoil.tmp" "$work/bin/mpsoil"
  bin=$work/bin/mpsoil
fi
log() { echo "reliability-evidence: $*" >&2; }

# ---- helpers ---------------------------------------------------------------
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.3f", b - a }'; }
stamp() { date -u +%Y-%m-%dT%H:%M:%SZ; }
quoted() { local q; q=$(printf '%q ' "$@"); echo "${q% }"; }  # a command line as the shell reads it
count_files() { [[ -d $1 ]] && find "$1" -maxdepth 1 -type f | wc -l || echo 0; }
# A process that has not ended (a zombie, ended but not yet waited for, has no VmRSS).
alive() { [[ -r /proc/$1/status ]] && grep -q '^VmRSS:' "/proc/$1/status" 2>/dev/null; }
rows() { [[ -f $1 ]] && wc -l <"$1" || echo 0; }
newest_ckpt() { { ls "$1"/checkpoints/*.ckpt 2>/dev/null || true; } | tail -1 | xargs -r basename; }
json_list() {  # json_list WORD...: a JSON list of strings (plain names only)
  local out="" w
  for w in "$@"; do out+="\"${w//\"/}\","; done
  echo "[${out%,}]"
}

# Facts of the running step, one "key<TAB>type<TAB>value" line each (types: n number,
# s string, b bool, j JSON); write_record turns them into the step's JSON record. A key
# a.0.b makes a list a of objects.
facts=""
fact() {
  local v=${3-}
  v=${v//$'\t'/ }
  v=${v//$'\n'/ | }
  printf '%s\t%s\t%s\n' "$1" "$2" "$v" >>"$facts"
}
begin_step() {
  facts=$work/$1.facts.tsv
  : >"$facts"
  fact started s "$(stamp)"
}
write_record() {  # write_record NAME
  fact finished s "$(stamp)"
  python3 - "$facts" "$records/$1.json" "$1" "$cmdline" "$root" "$bin_src" "$bin" <<'PY'
import hashlib, json, os, platform, subprocess, sys
facts, out, name, cmdline, root, binary_src, binary = sys.argv[1:8]
rec = {}

def put(path, value):
    keys = path.split(".")
    cur = rec
    for i, k in enumerate(keys):
        last = i == len(keys) - 1
        child = [] if not last and keys[i + 1].isdigit() else {}
        if isinstance(cur, list):
            k = int(k)
            while len(cur) <= k:
                cur.append(None)
            if last:
                cur[k] = value
            else:
                if cur[k] is None:
                    cur[k] = child
                cur = cur[k]
        else:
            if last:
                cur[k] = value
            else:
                cur = cur.setdefault(k, child)

for line in open(facts, encoding="utf-8", errors="replace"):
    line = line.rstrip("\n")
    if not line:
        continue
    key, typ, val = line.split("\t", 2)
    if val == "":
        v = None
    elif typ == "n":
        v = float(val) if any(c in val for c in ".eE") else int(val)
    elif typ == "b":
        v = val in ("1", "true", "yes")
    elif typ == "j":
        v = json.loads(val)
    else:
        v = val
    put(key, v)

def run(*cmd, strip=True):
    try:
        o = subprocess.run(cmd, cwd=root, capture_output=True, text=True, check=True).stdout
        return o.strip() if strip else o
    except Exception:
        return None

cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), None)
mem_kib = next((int(l.split()[1]) for l in open("/proc/meminfo") if l.startswith("MemTotal:")), None)
machine = {"nproc": int(run("nproc") or 0), "cpus_online": os.cpu_count(), "cpu_model": cpu,
           "memory_total_kib": mem_kib, "memory_total_gib": round(mem_kib / 2**20, 1) if mem_kib else None,
           "kernel": platform.release()}
status = run("git", "status", "--porcelain", "--untracked-files=no", strip=False)
git = {"revision": run("git", "rev-parse", "HEAD"), "branch": run("git", "rev-parse", "--abbrev-ref", "HEAD"),
       "dirty": bool(status), "modified_files": [l[3:] for l in (status or "").splitlines() if l.strip()]}
head = {"record": name, "date": rec.pop("started"), "finished": rec.pop("finished"), "machine": machine,
        "git": git, "command_line": cmdline}
if binary_src and name != "fuzz":
    h = hashlib.sha256(open(binary, "rb").read()).hexdigest()
    head["binary"] = {"path": os.path.relpath(binary_src, root), "run_as": os.path.relpath(binary, root),
                      "version": run(binary, "--version"), "sha256": h}
head.update(rec)
os.makedirs(os.path.dirname(out), exist_ok=True)
with open(out + ".tmp", "w") as f:
    json.dump(head, f, indent=1)
    f.write("\n")
os.replace(out + ".tmp", out)
print(f"reliability-evidence: wrote {os.path.relpath(out, root)}", file=sys.stderr)
PY
}

# ---- a. fuzzing ---------------------------------------------------------------
# parse_fuzz_log KEY LOG: facts from libFuzzer's output (coverage of its first and
# last status lines, the final stats of -print_final_stats=1).
parse_fuzz_log() {
  python3 - "$1" "$2" >>"$facts" <<'PY'
import json, re, sys
k, path = sys.argv[1:3]
lines = open(path, errors="replace").read().splitlines()
def out(key, typ, val):
    print(f"{k}.{key}\t{typ}\t{val}")
status = [l for l in lines if re.search(r"\bcov: \d+ ft: \d+", l)]
def cov(l, tag):
    m = re.search(r"cov: (\d+) ft: (\d+)", l)
    out(f"cov{tag}", "n", m[1])
    out(f"ft{tag}", "n", m[2])
    c = re.search(r"corp: (\d+)/(\S+)", l)
    if c:
        out(f"corpus_inputs{tag}", "n", c[1])
        out(f"corpus_bytes{tag}", "s", c[2])
inited = [l for l in status if "INITED" in l]
if inited:
    cov(inited[0], "_start")
if status:
    cov(status[-1], "")
for l in lines:
    m = re.match(r"stat::(\w+):\s+(\d+)", l)
    if m:
        out(f"stats.{m[1]}", "n", m[2])
    m = re.match(r"Done (\d+) runs in (\d+) second", l)
    if m:
        out("done_runs", "n", m[1])
        out("done_seconds", "n", m[2])
    m = re.match(r"INFO: seed corpus: files: (\d+)", l)
    if m:
        out("seed_files", "n", m[1])
execs = next((re.match(r"stat::number_of_executed_units:\s+(\d+)", l)[1] for l in lines
              if l.startswith("stat::number_of_executed_units")), "")
out("executions", "n", execs)
tail = [l for l in lines if re.search(r"DONE|^stat::|^Done |ERROR|SUMMARY|[Aa]rtifact|Test unit written", l)][-12:]
out("final_lines", "j", json.dumps(tail))
PY
}

# corpus_cov TARGET: "cov ft" of the committed corpus fuzz/corpus/TARGET, run once (-runs=0).
corpus_cov() {
  OMP_NUM_THREADS=1 nice -n 19 "build/fuzz/bin/fuzz_$1" -runs=0 "fuzz/corpus/$1" 2>&1 |
    sed -n 's/.*INITED cov: \([0-9]*\) ft: \([0-9]*\).*/\1 \2/p' | tail -1
}

step_fuzz() {
  begin_step fuzz
  local dir=$work/fuzz
  mkdir -p "$dir"
  fact parameters.seconds_per_target n "$fuzz_seconds"
  # shellcheck disable=SC2086  # the list splits into its names
  fact parameters.targets j "$(json_list ${fuzz_targets//,/ })"
  fact parameters.merge b "$merge"
  fact parameters.runner s "scripts/fuzz.sh run TARGET $fuzz_seconds: -dict -max_len -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -max_total_time, under nice -n 19, ASan + UBSan (fuzz preset, clang 14)"
  fact fuzzer s "$(clang++-14 --version 2>/dev/null | head -1)"
  if ((build)); then
    log "fuzz: scripts/fuzz.sh build (log $dir/build.log)"
    scripts/fuzz.sh build >"$dir/build.log" 2>&1 || { log "the fuzz build failed: $dir/build.log"; exit 1; }
  fi
  local i=0 t k rc start before after new crashes cov ft
  for t in ${fuzz_targets//,/ }; do
    k=targets.$i
    fact "$k.target" s "$t"
    fact "$k.seconds_requested" n "$fuzz_seconds"
    fact "$k.command" s "scripts/fuzz.sh run $t $fuzz_seconds"
    fact "$k.corpus_committed_before" n "$(count_files "fuzz/corpus/$t")"
    read -r cov ft <<<"$(corpus_cov "$t")" || true
    fact "$k.corpus_committed_cov_before" n "${cov:-}"
    fact "$k.corpus_committed_ft_before" n "${ft:-}"
    fact "$k.corpus_work_before" n "$(count_files "build/fuzz/corpus/$t")"
    mkdir -p "build/fuzz/artifacts/$t"
    before=$(ls "build/fuzz/artifacts/$t")
    log "fuzz: $t for $fuzz_seconds s (log $dir/$t.log)"
    start=$(now)
    set +e
    scripts/fuzz.sh run "$t" "$fuzz_seconds" >"$dir/$t.log" 2>&1
    rc=$?
    set -e
    fact "$k.seconds" n "$(since "$start")"
    fact "$k.exit_code" n "$rc"
    parse_fuzz_log "$k" "$dir/$t.log"
    after=$(ls "build/fuzz/artifacts/$t")
    new=$(comm -13 <(echo "$before" | sort) <(echo "$after" | sort) | grep . || true)
    crashes=$(grep -c . <<<"$new" || true)
    # A failing run without an artifact (a missing binary, say) counts as a crash too.
    ((rc != 0 && crashes == 0)) && crashes=1
    fact "$k.crashes" n "$crashes"
    # shellcheck disable=SC2086  # libFuzzer's names: crash-<sha1> and the like
    fact "$k.artifacts_new" j "$(json_list $new)"
    # shellcheck disable=SC2086
    fact "$k.artifacts_present" j "$(json_list $after)"
    fact "$k.corpus_work_after" n "$(count_files "build/fuzz/corpus/$t")"
    if ((merge && rc == 0)); then
      log "fuzz: merging into fuzz/corpus/$t"
      start=$(now)
      if scripts/fuzz.sh merge "$t" >"$dir/$t.merge.log" 2>&1; then
        fact "$k.merged" b 1
        fact "$k.merge_seconds" n "$(since "$start")"
      else
        fact "$k.merged" b 0
        log "the merge of $t failed: $dir/$t.merge.log"
      fi
    else
      fact "$k.merged" b 0
    fi
    fact "$k.corpus_committed_after" n "$(count_files "fuzz/corpus/$t")"
    cov="" ft=""
    read -r cov ft <<<"$(corpus_cov "$t")" || true
    fact "$k.corpus_committed_cov_after" n "${cov:-}"
    fact "$k.corpus_committed_ft_after" n "${ft:-}"
    log "fuzz: $t: exit $rc, $(grep -m1 -o 'number_of_executed_units: [0-9]*' "$dir/$t.log" || echo 'no stats'), crashes $crashes"
    i=$((i + 1))
  done
  write_record fuzz
}

# ---- b. soak ------------------------------------------------------------------
step_soak() {
  begin_step soak
  local dir=$work/soak
  rm -rf "$dir"
  mkdir -p "$dir"
  local args=(run "$soak_case" --set "simulation.end_time=$soak_end_time" --set "output.frame_interval=1 s"
    "${soak_sets[@]}" --out "$dir/run" --quiet)
  fact parameters.case s "$soak_case"
  fact parameters.seconds_requested n "$soak_seconds"
  fact parameters.sample_interval_s n "$soak_interval"
  fact parameters.end_time s "$soak_end_time"
  fact command s "mpsoil $(quoted "${args[@]}")"
  fact how_it_lasts s "One run: simulation.end_time = $soak_end_time lies far beyond what the run reaches in the requested time, and the script stops it with SIGTERM once the time is up (it finishes its step, writes a checkpoint and exits 143)"
  # The first-minute sample: the first one taken 60 s or more after the start (the 60-s sample
  # at the default interval); earlier ones (a shorter --soak-interval) are shown, not judged.
  local ref_at=$(( (60 + soak_interval - 1) / soak_interval * soak_interval ))
  fact reference_rule s "the reference is the first-minute sample, the VmRSS sample taken ${ref_at} s after the start; every later sample must lie within 5 % of it (|rss / reference - 1| <= 0.05)"
  log "soak: $soak_case for $soak_seconds s, VmRSS every $soak_interval s ($dir)"
  local start pid k=0 target rss hwm last ref="" ref_t="" judged=0 maxdev=0 within=1 dev
  start=$(now)
  "$bin" "${args[@]}" >"$dir/console.log" 2>&1 &
  pid=$!
  while :; do
    target=$(((k + 1) * soak_interval))
    ((target <= soak_seconds)) || break
    while alive "$pid" && awk -v a="$(since "$start")" -v t="$target" 'BEGIN { exit !(a < t) }'; do
      sleep "$(awk -v a="$(since "$start")" -v t="$target" 'BEGIN { r = t - a; printf "%.2f", r < 1 ? (r > 0 ? r : 0) : 1 }')"
    done
    alive "$pid" || break
    rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$pid/status" 2>/dev/null || true)
    hwm=$(awk '/^VmHWM:/ { print $2 }' "/proc/$pid/status" 2>/dev/null || true)
    [[ -n $rss ]] || break  # it ended just now
    last=$(tail -1 "$dir/run/log.csv" 2>/dev/null || true)
    fact "samples.$k.t_s" n "$(since "$start")"
    fact "samples.$k.rss_kib" n "$rss"
    fact "samples.$k.hwm_kib" n "$hwm"
    fact "samples.$k.sim_time_s" n "$(cut -d, -f1 <<<"$last" | grep -E '^[0-9.eE+-]+$' || true)"
    fact "samples.$k.step" n "$(cut -d, -f2 <<<"$last" | grep -E '^[0-9]+$' || true)"
    if ((target < ref_at)); then
      fact "samples.$k.role" s "before the first minute (not judged)"
    elif [[ -z $ref ]]; then
      ref=$rss
      ref_t=$target
      fact "samples.$k.role" s reference
    else
      judged=$((judged + 1))
      fact "samples.$k.role" s judged
      dev=$(awk -v r="$rss" -v f="$ref" 'BEGIN { d = (r / f - 1) * 100; printf "%.3f", d }')
      awk -v d="$dev" -v m="$maxdev" 'BEGIN { exit !((d < 0 ? -d : d) > (m < 0 ? -m : m)) }' && maxdev=$dev
      awk -v d="$dev" 'BEGIN { exit !(d > 5 || d < -5) }' && within=0
    fi
    log "soak: $(since "$start") s: VmRSS $rss kB${ref:+ (reference $ref kB)}"
    k=$((k + 1))
  done
  # Up to the requested time (past the last sample when it is not a multiple of the interval).
  while alive "$pid" && awk -v a="$(since "$start")" -v t="$soak_seconds" 'BEGIN { exit !(a < t) }'; do
    sleep 0.5
  done
  local ended_by rc
  if alive "$pid"; then
    ended_by="SIGTERM from this script at the requested time"
    kill -TERM "$pid"
  else
    ended_by="the run ended by itself before the requested time"
  fi
  set +e
  wait "$pid"
  rc=$?
  set -e
  fact wall_s n "$(since "$start")"
  fact exit_code n "$rc"
  fact ended_by s "$ended_by"
  fact console_tail s "$(tail -3 "$dir/console.log")"
  last=$(tail -1 "$dir/run/log.csv" 2>/dev/null || true)
  fact final.sim_time_s n "$(cut -d, -f1 <<<"$last" | grep -E '^[0-9.eE+-]+$' || true)"
  fact final.step n "$(cut -d, -f2 <<<"$last" | grep -E '^[0-9]+$' || true)"
  fact reference.t_s n "$ref_t"
  fact reference.rss_kib n "$ref"
  fact samples_after_reference n "$judged"
  fact max_deviation_pct n "$maxdev"
  if ((judged == 0)); then fact within_5pct b ""; else fact within_5pct b "$within"; fi
  log "soak: ended ($ended_by), exit $rc, largest deviation from the reference $maxdev %"
  write_record soak
}

# ---- c. kill and resume ---------------------------------------------------------
# same_uct REF DIR: prints what differs between two finished UCT folders (nothing when identical).
same_uct() {
  local d="" f
  cmp -s "$1/uct.csv" "$2/uct.csv" || d+="uct.csv "
  cmp -s <(grep -v '"wall_time_s"' "$1/summary.json") <(grep -v '"wall_time_s"' "$2/summary.json" 2>/dev/null) ||
    d+="summary.json "
  cmp -s "$1/particles.pvd" "$2/particles.pvd" || d+="particles.pvd "
  for f in "$1"/frames/*.vtu; do
    [[ -e $f ]] || continue
    cmp -s "$f" "$2/frames/$(basename "$f")" || { d+="frames "; break; }
  done
  [[ $(ls "$1/frames" 2>/dev/null | wc -l) == $(ls "$2/frames" 2>/dev/null | wc -l) ]] || d+="frame-count "
  [[ ! -e $2/checkpoints ]] || d+="checkpoints-left "
  echo "$d"
}

step_kill() {
  begin_step kill_resume
  local dir=$work/kill
  rm -rf "$dir"
  mkdir -p "$dir"
  ((${#kill_sets[@]})) || kill_sets=(--set uct.dimension=2 --set uct.particle_spacing=3mm --set uct.duration=600s
    --set time_step.dt_max=0.5s)
  local uct=(uct "${kill_sets[@]}" --quiet)
  # The checkpoint options are not part of the stored input: a resumed run is given them again.
  local resume_opts=(--quiet --checkpoint-steps "$kill_ckpt_steps")
  if [[ -n $kill_threads ]]; then
    uct+=(--threads "$kill_threads")
    resume_opts+=(--threads "$kill_threads")
  fi
  [[ -n $kill_seed ]] || kill_seed=$(($(date +%s%N) % 32768))
  RANDOM=$kill_seed
  fact parameters.kills_requested n "$kills"
  fact parameters.seed n "$kill_seed"
  fact parameters.checkpoint_steps n "$kill_ckpt_steps"
  fact command s "mpsoil $(quoted "${uct[@]}") --out DIR --checkpoint-steps $kill_ckpt_steps; after a kill: mpsoil uct --resume DIR ${resume_opts[*]}"
  fact compared s "uct.csv, summary.json less its wall_time_s line, particles.pvd and every frame, with cmp; and no checkpoint left behind"
  log "kill: the uninterrupted UCT ($dir/ref)"
  local start w_ms
  start=$(now)
  "$bin" "${uct[@]}" --out "$dir/ref" >"$dir/ref.log" 2>&1 || { log "the uninterrupted UCT failed: $dir/ref.log"; exit 1; }
  w_ms=$(awk -v s="$(since "$start")" 'BEGIN { printf "%d", s * 1000 }')
  fact reference.wall_s n "$(awk -v m="$w_ms" 'BEGIN { printf "%.3f", m / 1000 }')"
  fact reference.steps n "$(($(rows "$dir/ref/uct.csv") - 2))"
  fact reference.frames n "$(ls "$dir/ref/frames" | wc -l)"
  if [[ -n $kill_window_ms ]]; then
    fact kill_window s "uniform in [0, $kill_window_ms ms] after each start or resume (--kill-window-ms; the uninterrupted run takes $w_ms ms)"
    w_ms=$kill_window_ms
  else
    fact kill_window s "uniform in [0, $w_ms ms] after each start or resume (the uninterrupted run's wall time)"
  fi

  local run="$dir/run" fresh=1 nkill=0 attempt=0 nrun=0 run_kills=0 run_restarts=0 before_first=0 failures=0
  local identical=0 completed=0 finished_before_kill=0 pid d rc ck rows_now diff launch
  start=$(now)
  finish_run() {  # finish_run HOW: compare the finished run, start a new one next time
    diff=$(same_uct "$dir/ref" "$run")
    fact "runs.$nrun.kills" n "$run_kills"
    fact "runs.$nrun.restarts_from_scratch" n "$run_restarts"
    fact "runs.$nrun.ended" s "$1"
    fact "runs.$nrun.identical" b "$([[ -z $diff ]] && echo 1 || echo 0)"
    fact "runs.$nrun.differs" s "$diff"
    completed=$((completed + 1))
    [[ -z $diff ]] && identical=$((identical + 1))
    [[ -z $diff ]] || { log "kill: run $nrun differs from the uninterrupted run: $diff"; cp -r "$run" "$dir/differing_run_$nrun"; }
    nrun=$((nrun + 1))
    run_kills=0
    run_restarts=0
    fresh=1
  }
  while ((nkill < kills)); do
    attempt=$((attempt + 1))
    if ((failures > 10)); then
      log "kill: more than 10 failed starts; stopping"
      break
    fi
    if ((fresh)); then
      rm -rf "$run"
      launch=fresh
      "$bin" "${uct[@]}" --out "$run" --checkpoint-steps "$kill_ckpt_steps" >>"$dir/runs.log" 2>&1 &
    else
      launch=resume
      "$bin" uct --resume "$run" "${resume_opts[@]}" >>"$dir/runs.log" 2>&1 &
    fi
    pid=$!
    d=$(((RANDOM * 32768 + RANDOM) % (w_ms + 1)))
    sleep "$(printf '%d.%03d' $((d / 1000)) $((d % 1000)))"
    kill -KILL "$pid" 2>/dev/null || true
    set +e
    wait "$pid" 2>/dev/null  # (bash's "Killed" notice)
    rc=$?
    set -e
    if ((rc == 0)); then
      # It finished before the kill.
      finished_before_kill=$((finished_before_kill + 1))
      finish_run "finished ($launch) before its kill at $d ms"
      continue
    fi
    if ((rc != 137)); then
      failures=$((failures + 1))
      fact "failures.$((failures - 1))" s "attempt $attempt ($launch): exit $rc: $(tail -2 "$dir/runs.log")"
      log "kill: attempt $attempt ($launch) exited $rc; see $dir/runs.log"
      cp -r "$run" "$dir/failed_$attempt" 2>/dev/null || true
      fresh=1
      continue
    fi
    ck=$(newest_ckpt "$run")
    rows_now=$(rows "$run/uct.csv")
    fact "kills.$nkill.run" n "$nrun"
    fact "kills.$nkill.launch" s "$launch"
    fact "kills.$nkill.after_ms" n "$d"
    fact "kills.$nkill.uct_csv_rows" n "$rows_now"
    fact "kills.$nkill.checkpoint" s "$ck"
    if [[ -n $ck ]]; then
      fact "kills.$nkill.then" s resume
      fresh=0
    elif [[ $launch == fresh ]]; then
      fact "kills.$nkill.then" s "restart from scratch (no checkpoint yet)"
      before_first=$((before_first + 1))
      run_restarts=$((run_restarts + 1))
      fresh=1
    else
      # A resumed run with no checkpoint left: killed after it had finished and removed them.
      fact "kills.$nkill.then" s "none: the run had finished (its checkpoints removed)"
      nkill=$((nkill + 1))
      run_kills=$((run_kills + 1))
      finish_run "killed after finishing"
      continue
    fi
    nkill=$((nkill + 1))
    run_kills=$((run_kills + 1))
  done
  if ((!fresh)); then
    # The last run: resumed to its end without a kill.
    if "$bin" uct --resume "$run" "${resume_opts[@]}" >>"$dir/runs.log" 2>&1; then
      finish_run "resumed to its end after the last kill"
    else
      failures=$((failures + 1))
      fact "failures.$((failures - 1))" s "the last resume failed: $(tail -2 "$dir/runs.log")"
    fi
  fi
  fact wall_s n "$(since "$start")"
  fact kills_done n "$nkill"
  fact kills_before_first_checkpoint n "$before_first"
  fact kills_before_first_checkpoint_handling s "the run was restarted from scratch (its folder removed): there was nothing to resume"
  fact starts_finished_before_their_kill n "$finished_before_kill"
  fact runs_completed n "$completed"
  fact runs_identical n "$identical"
  fact failures_count n "$failures"
  fact all_identical b "$((completed > 0 && identical == completed && failures == 0))"
  log "kill: $nkill kills ($before_first before the first checkpoint), $completed runs finished, $identical identical, $failures failures"
  write_record kill_resume
}

# ---- d. calibration killed during a trial ------------------------------------------
step_calibrate() {
  begin_step calibration_resume
  local dir=$work/calibrate
  rm -rf "$dir"
  mkdir -p "$dir"
  # 2-D, 2 mm: trials of about 2 s; the tight tolerance makes it 4 trials, so the
  # kill after 2 lands in the third with 2 finished before it and 1 after.
  ((${#calib_sets[@]})) || calib_sets=(--set uct.dimension=2 --set uct.particle_spacing=2mm)
  local cal=(calibrate "${calib_sets[@]}" --target-strength "45 kPa" --tolerance "0.01 %" --threads-per-run 1
    --runs-at-once 1 --checkpoint-minutes 0.005)
  fact parameters.kill_after_trials n "$calib_kill_after"
  fact command s "mpsoil $(quoted "${cal[@]}") --quiet --out DIR; after the kill: the same without --quiet, with --resume"
  log "calibrate: the uninterrupted calibration ($dir/ref)"
  local start
  start=$(now)
  "$bin" "${cal[@]}" --quiet --out "$dir/ref" >"$dir/ref.log" 2>&1 || { log "the uninterrupted calibration failed: $dir/ref.log"; exit 1; }
  fact reference.wall_s n "$(since "$start")"
  log "calibrate: killed after $calib_kill_after trials, during the next one"
  local k="$dir/killed" pid n trial i
  "$bin" "${cal[@]}" --quiet --out "$k" >"$dir/killed.log" 2>&1 &
  pid=$!
  for i in $(seq 1 6000); do
    [[ -f $k/journal.jsonl && $(wc -l <"$k/journal.jsonl") -ge $((calib_kill_after + 1)) ]] && break
    alive "$pid" || break
    sleep 0.02
  done
  n=$((calib_kill_after + 1))
  trial=$(printf '%04d' "$n")
  # Kill once the running trial has a checkpoint, so that it continues from it.
  for i in $(seq 1 3000); do
    ls "$k/trials/$trial/checkpoints/"*.ckpt >/dev/null 2>&1 && break
    alive "$pid" || break
    sleep 0.02
  done
  local killed=0
  if alive "$pid"; then
    kill -KILL "$pid"
    killed=1
  fi
  wait "$pid" 2>/dev/null || true
  sleep 0.5
  fact killed_during_trial b "$killed"
  fact trials_finished_before_kill n "$(($(rows "$k/journal.jsonl") - 1))"
  fact running_trial.number n "$n"
  fact running_trial.uct_csv_rows_at_kill n "$(rows "$k/trials/$trial/uct.csv")"
  fact running_trial.checkpoint_at_kill s "$(newest_ckpt "$k/trials/$trial")"
  fact orphan_trial_processes n "$(pgrep -f "$k/trials" | wc -l || true)"
  # The finished trials' files, to see on resume that none of them is run again.
  python3 - "$k" >"$dir/finished_trials.sha256" <<'PY'
import hashlib, json, os, sys
k = sys.argv[1]
lines = open(os.path.join(k, "journal.jsonl")).read().splitlines()[1:]
for l in lines:
    t = json.loads(l)
    d = os.path.join(k, t["out_dir"])
    for f in (os.path.join(d, "uct.csv"), os.path.join(d, "summary.json"), d + ".log"):
        if os.path.exists(f):
            print(hashlib.sha256(open(f, "rb").read()).hexdigest(), os.path.relpath(f, k))
PY
  log "calibrate: resuming"
  local rc
  start=$(now)
  set +e
  "$bin" "${cal[@]}" --out "$k" --resume >"$dir/resume.log" 2>&1
  rc=$?
  set -e
  fact resume.exit_code n "$rc"
  fact resume.wall_s n "$(since "$start")"
  fact resume.console s "$(grep -i "journal\|resum\|^trial" "$dir/resume.log" | head -6)"
  python3 - "$dir/ref" "$k" "$dir/finished_trials.sha256" "$trial" >>"$facts" <<'PY'
import hashlib, json, os, sys
ref, k, sums, cut = sys.argv[1:5]
def out(key, typ, val):
    print(f"{key}\t{typ}\t{val}")
changed = []
for l in open(sums):
    h, f = l.split(None, 1)
    f = f.strip()
    p = os.path.join(k, f)
    if not os.path.exists(p) or hashlib.sha256(open(p, "rb").read()).hexdigest() != h:
        changed.append(f)
out("finished_trial_files_checked", "n", sum(1 for _ in open(sums)))
out("finished_trial_files_changed", "j", json.dumps(changed))
try:
    a = json.load(open(os.path.join(ref, "calibration.json")))
    b = json.load(open(os.path.join(k, "calibration.json")))
except Exception as e:
    out("error", "s", f"no calibration.json: {e}")
    sys.exit(0)
journal = [json.loads(l) for l in open(os.path.join(k, "journal.jsonl")).read().splitlines()[1:]]
keys = [json.dumps(t["settings"]) for t in journal]
out("journal_trials", "n", len(journal))
out("journal_duplicate_trials", "n", len(keys) - len(set(keys)))
out("trials_reused", "n", b["trials_reused"])
out("trials_run_after_resume", "n", b["trials_run"])
out("reference.trials", "n", len(a["trials"]))
out("reference.fitted", "j", json.dumps(a["fitted"]))
out("reference.qu_Pa", "n", repr(a["best"]["qu_Pa"]))
out("reference.converged", "b", int(bool(a["converged"])))
out("resumed.fitted", "j", json.dumps(b["fitted"]))
out("resumed.qu_Pa", "n", repr(b["best"]["qu_Pa"]))
out("resumed.converged", "b", int(bool(b["converged"])))
out("same_answer", "b", int(a["fitted"] == b["fitted"] and a["best"]["qu_Pa"] == b["best"]["qu_Pa"]
                          and a["converged"] == b["converged"]))
out("same_trial_count", "b", int(b["trials_run"] + b["trials_reused"] == len(a["trials"])))
# Every trial's curve is the uninterrupted calibration's, the cut one included.
diff = [t["out_dir"] for t in a["trials"]
        if open(os.path.join(ref, t["out_dir"], "uct.csv"), "rb").read()
        != (open(os.path.join(k, t["out_dir"], "uct.csv"), "rb").read()
            if os.path.exists(os.path.join(k, t["out_dir"], "uct.csv")) else b"")]
out("trial_curves_differing", "j", json.dumps(diff))
log = os.path.join(k, "trials", cut + ".log")
text = open(log, errors="replace").read() if os.path.exists(log) else ""
resumed = [l.strip() for l in text.splitlines() if "resuming" in l]
out("cut_trial_continued_from_checkpoint", "b", int(bool(resumed)))
out("cut_trial_log_line", "s", resumed[0] if resumed else "")
PY
  log "calibrate: $(grep -E '^(same_answer|trials_reused|finished_trial_files_changed)' "$facts" | tr '\t\n' ' ;')"
  write_record calibration_resume
}

log "records -> $records, scratch -> $work"
want fuzz && step_fuzz
want soak && step_soak
want kill && step_kill
want calibrate && step_calibrate
if ((doc)) && [[ $records == "$root/docs/reliability" ]]; then
  python3 scripts/gen-reliability.py docs/reliability docs/RELIABILITY.md
fi
log "done"
exit 0
}
