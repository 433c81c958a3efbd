#!/usr/bin/env python3
"""Regenerates docs/RELIABILITY.md from the evidence records that
scripts/reliability-evidence.sh writes (docs/reliability/*.json, one per step),
judging each against the criteria of issue 40. The document is generated, never
typed; a missing record or a criterion not met is said so at its top.

    scripts/gen-reliability.py [RECORDS_DIR [OUTPUT]]   (docs/reliability docs/RELIABILITY.md)
"""
import json
import os
import sys

# The figures.
FUZZ_TARGETS = ["scenario", "units", "stl", "curve"]
FUZZ_SECONDS = 600
SOAK_SECONDS = 1800
SOAK_INTERVAL = 60
SOAK_TOLERANCE_PCT = 5.0
KILLS = 100

READERS = {"scenario": "scenario parser", "units": "units parser", "stl": "STL reader",
           "curve": "measured-curve reader"}


def num(v, digits=0):
    """A number with thin groups (4 780 119), or a dash."""
    if v is None:
        return "–"
    if isinstance(v, float) and digits:
        return f"{v:,.{digits}f}".replace(",", " ")
    if isinstance(v, (int, float)):
        return f"{round(v):,}".replace(",", " ")
    return str(v)


def cell(v):
    return str(v).replace("|", "\\|").replace("\n", " ")


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(cell(c) for c in r) + " |" for r in rows]
    return "\n".join(out) + "\n"


def verdict(fails):
    return "PASS" if not fails else "**FAIL**: " + "; ".join(fails)


def load(records, name):
    path = os.path.join(records, name + ".json")
    if not os.path.exists(path):
        return None, f"`{os.path.relpath(path)}` is missing"
    try:
        return json.load(open(path)), None
    except (OSError, ValueError) as e:
        return None, f"`{os.path.relpath(path)}` cannot be read ({e})"


def provenance(r):
    m, g = r.get("machine", {}), r.get("git", {})
    rev = (g.get("revision") or "unknown")[:12] + (" (with uncommitted changes)" if g.get("dirty") else "")
    mem = f"{m.get('memory_total_gib')} GiB" if m.get("memory_total_gib") is not None else "?"
    binary = r.get("binary")
    b = f"; binary `{binary['version']}`" if binary else ""
    return (f"Recorded {r.get('date')} – {r.get('finished')} on {m.get('nproc')} cores "
            f"({m.get('cpu_model')}), {mem}; git {rev}{b}.  \n"
            f"Command: `{r.get('command_line')}`\n")


# ---- the criteria ------------------------------------------------------------


def judge_fuzz(r):
    fails, notes = [], []
    by = {t["target"]: t for t in r.get("targets", [])}
    for name in FUZZ_TARGETS:
        t = by.get(name)
        if t is None:
            fails.append(f"{name}: not fuzzed")
            continue
        if (t.get("seconds") or 0) < FUZZ_SECONDS:
            fails.append(f"{name}: {num(t.get('seconds'))} s < {FUZZ_SECONDS} s")
        if t.get("crashes") or t.get("exit_code"):
            fails.append(f"{name}: {t.get('crashes')} crash(es), exit code {t.get('exit_code')}, "
                         f"artifacts {', '.join(t.get('artifacts_new') or []) or 'none'}")
        if not t.get("executions"):
            fails.append(f"{name}: no executions reported")
        old = sorted(set(t.get("artifacts_present") or []) - set(t.get("artifacts_new") or []))
        if old:
            notes.append(f"{name}: older artifacts in build/fuzz/artifacts/{name}: {', '.join(old)}")
    return fails, notes


def judge_soak(r):
    fails = []
    if (r.get("wall_s") or 0) < SOAK_SECONDS:
        fails.append(f"lasted {num(r.get('wall_s'))} s < {SOAK_SECONDS} s")
    ended = r.get("ended_by", "")
    if not (r.get("exit_code") == 143 and ended.startswith("SIGTERM")) and r.get("exit_code") != 0:
        fails.append(f"the run ended with exit code {r.get('exit_code')} ({ended})")
    interval = r.get("parameters", {}).get("sample_interval_s")
    if interval is None or interval > SOAK_INTERVAL:
        fails.append(f"RSS sampled every {interval} s, not every {SOAK_INTERVAL} s")
    if r.get("within_5pct") is None:
        fails.append("no RSS sample after the first-minute sample: nothing to compare")
    elif not r["within_5pct"]:
        fails.append(f"VmRSS strayed {num(r.get('max_deviation_pct'), 2)} % from the first-minute sample "
                     f"(allowed ±{SOAK_TOLERANCE_PCT:g} %)")
    return fails, []


def judge_kill(r):
    fails = []
    if (r.get("kills_done") or 0) < KILLS:
        fails.append(f"{r.get('kills_done')} kills < {KILLS}")
    if r.get("failures_count"):
        fails.append(f"{r['failures_count']} start(s) failed: {'; '.join(r.get('failures') or [])}")
    if not r.get("runs_completed"):
        fails.append("no run finished, nothing compared")
    elif r.get("runs_identical") != r.get("runs_completed"):
        bad = [f"run {i}: {x.get('differs')}" for i, x in enumerate(r.get("runs", [])) if not x.get("identical")]
        fails.append(f"{r['runs_completed'] - r['runs_identical']} finished run(s) differ: {'; '.join(bad)}")
    return fails, []


def judge_calibration(r):
    fails, notes = [], []
    if "error" in r:
        fails.append(r["error"])
    if not r.get("killed_during_trial"):
        fails.append("the calibration ended before it could be killed")
    if not r.get("trials_finished_before_kill"):
        fails.append("no trial had finished before the kill")
    if (r.get("resume") or {}).get("exit_code") != 0:
        fails.append(f"the resumed calibration exited {(r.get('resume') or {}).get('exit_code')}")
    if r.get("finished_trial_files_changed"):
        fails.append(f"finished trials were run again: {', '.join(r['finished_trial_files_changed'])} changed")
    if r.get("journal_duplicate_trials"):
        fails.append(f"{r['journal_duplicate_trials']} trial(s) twice in the journal")
    if r.get("trials_reused") != r.get("trials_finished_before_kill"):
        fails.append(f"{r.get('trials_reused')} trials reused, {r.get('trials_finished_before_kill')} had finished")
    if not r.get("same_answer"):
        fails.append(f"the answer differs: fitted {r.get('resumed', {}).get('fitted')} vs "
                     f"{r.get('reference', {}).get('fitted')}, q_u {r.get('resumed', {}).get('qu_Pa')} vs "
                     f"{r.get('reference', {}).get('qu_Pa')}")
    if r.get("orphan_trial_processes"):
        notes.append(f"{r['orphan_trial_processes']} trial process(es) outlived the killed calibration")
    if r.get("trial_curves_differing"):
        notes.append(f"trial curves differing from the uninterrupted calibration's: "
                     f"{', '.join(r['trial_curves_differing'])}")
    if r.get("killed_during_trial") and not r.get("cut_trial_continued_from_checkpoint"):
        notes.append("the cut trial started again from its beginning (it had no checkpoint)")
    return fails, notes


# ---- the sections ------------------------------------------------------------


def section_fuzz(r):
    rows = []
    for t in r.get("targets", []):
        eps = (t.get("executions") or 0) / t["seconds"] if t.get("seconds") else None
        rows.append([f"`{t['target']}`", num(t.get("seconds")), num(t.get("executions")), num(eps),
                     num(t.get("crashes")), ", ".join(t.get("artifacts_new") or []) or "none",
                     f"{num(t.get('cov_start'))} → {num(t.get('cov'))}",
                     f"{num(t.get('ft_start'))} → {num(t.get('ft'))}",
                     f"{num(t.get('corpus_committed_before'))} → {num(t.get('corpus_committed_after'))}"
                     + ("" if t.get("merged") else " (not merged)"),
                     f"{num(t.get('corpus_committed_cov_before'))} → {num(t.get('corpus_committed_cov_after'))}",
                     f"{num(t.get('corpus_work_before'))} → {num(t.get('corpus_work_after'))}"])
    p = r.get("parameters", {})
    out = [f"{num(p.get('seconds_per_target'))} s per target, one after another: {p.get('runner')}.  \n"
           f"{r.get('fuzzer') or ''}\n",
           table(["target", "seconds", "executions", "exec/s", "crashes", "new artifacts",
                  "cov (start → end)", "ft (start → end)", "committed corpus, files (before → after merge)",
                  "committed corpus, cov",
                  "build/fuzz/corpus, files (before → after)"], rows),
           "*cov*: instrumented edges reached, *ft*: libFuzzer's features (edges with hit-count "
           "buckets), from its first (INITED) and last status lines. The committed corpus is "
           "`fuzz/corpus/TARGET`; `scripts/fuzz.sh merge TARGET` minimises it together with the run's new "
           "inputs (`build/fuzz/corpus/TARGET`) by edges, so its edges (*committed corpus, cov*: the "
           "corpus run once, `-runs=0`) grow while its file count may shrink.\n"]
    return "\n".join(out)


def section_soak(r):
    p = r.get("parameters", {})
    ref = (r.get("reference") or {}).get("rss_kib")
    rows = []
    for s in r.get("samples", []):
        dev = (s["rss_kib"] / ref - 1) * 100 if ref and s.get("rss_kib") else None
        role = s.get("role", "judged")
        vs = ("reference" if role == "reference" else f"{dev:+.2f}" + ("" if role == "judged" else " (not judged)")
              if dev is not None else "–")
        rows.append([num(s.get("t_s")), num(s.get("rss_kib")), vs, num(s.get("hwm_kib")),
                     num(s.get("sim_time_s"), 3) if s.get("sim_time_s") is not None else "–", num(s.get("step"))])
    final = r.get("final", {})
    return "\n".join([
        f"`{r.get('command')}`  \n"
        f"{r.get('how_it_lasts')}.  \n"
        f"Lasted {num(r.get('wall_s'))} s (asked: {num(p.get('seconds_requested'))} s); ended by "
        f"{r.get('ended_by')}, exit code {r.get('exit_code')}; simulated time reached "
        f"{num(final.get('sim_time_s'), 3)} s in {num(final.get('step'))} steps.  \n"
        f"Reference: {r.get('reference_rule')}. Largest deviation: {num(r.get('max_deviation_pct'), 2)} %.\n",
        table(["t [s]", "VmRSS [kB]", "vs reference [%]", "VmHWM [kB]", "simulated time [s]", "step"], rows)])


def section_kill(r):
    p, ref = r.get("parameters", {}), r.get("reference", {})
    kills = r.get("kills", [])
    fresh = sum(1 for k in kills if k.get("launch") == "fresh")
    rows = [[i, x.get("kills"), x.get("restarts_from_scratch"), x.get("ended"),
             "yes" if x.get("identical") else f"**NO** ({x.get('differs')})"] for i, x in enumerate(r.get("runs", []))]
    at = sorted(k.get("uct_csv_rows") or 0 for k in kills)
    spread = (f"The kills landed between {at[0]} and {at[-1]} rows of uct.csv (median {at[len(at) // 2]}) "
              f"of the {num(ref.get('steps'))} steps" if at else "")
    return "\n".join([
        f"`{r.get('command')}`  \n"
        f"Kill moments: {r.get('kill_window')}, seed {p.get('seed')} (`--kill-seed`); checkpoints every "
        f"{p.get('checkpoint_steps')} steps. Compared: {r.get('compared')}. The uninterrupted run: "
        f"{num(ref.get('steps'))} steps, {ref.get('frames')} frames, {num(ref.get('wall_s'), 2)} s.\n",
        table(["kills", "of them before the first checkpoint", "kills of a fresh start / of a resumed run",
               "starts that finished before their kill", "runs finished and compared", "bitwise identical",
               "failed starts", "wall time [s]"],
              [[num(r.get("kills_done")), num(r.get("kills_before_first_checkpoint")),
                f"{fresh} / {len(kills) - fresh}", num(r.get("starts_finished_before_their_kill")),
                num(r.get("runs_completed")), num(r.get("runs_identical")), num(r.get("failures_count")),
                num(r.get("wall_s"))]]),
        f"A kill before the first checkpoint: {r.get('kills_before_first_checkpoint_handling')}. "
        f"{spread}.\n",
        "Each run from its start to its end:\n",
        table(["run", "kills", "restarts from scratch", "how it ended", "identical"], rows)])


def section_calibration(r):
    ref, res, cut = r.get("reference", {}), r.get("resumed", {}), r.get("running_trial", {})
    return "\n".join([
        f"`{r.get('command')}`\n",
        table(["", "uninterrupted", "killed and resumed"], [
            ["trials", num(ref.get("trials")),
             f"{num(r.get('trials_finished_before_kill'))} finished before the kill, then "
             f"{num(r.get('trials_run_after_resume'))} run and {num(r.get('trials_reused'))} reused"],
            ["fitted", json.dumps(ref.get("fitted")), json.dumps(res.get("fitted"))],
            ["q_u [Pa]", repr(ref.get("qu_Pa")), repr(res.get("qu_Pa"))],
            ["converged", ref.get("converged"), res.get("converged")]]),
        f"Killed during trial {cut.get('number')} ({cut.get('uct_csv_rows_at_kill')} rows of its uct.csv, "
        f"checkpoint `{cut.get('checkpoint_at_kill')}`); on resume: "
        f"`{r.get('cut_trial_log_line') or 'no resumption line in its log'}`.  \n"
        f"Finished trials' files (uct.csv, summary.json, log) hashed before the resume, checked after: "
        f"{num(r.get('finished_trial_files_checked'))}, changed: "
        f"{', '.join(r.get('finished_trial_files_changed') or []) or 'none'}; trials twice in the journal: "
        f"{num(r.get('journal_duplicate_trials'))}; trial processes left after the kill: "
        f"{num(r.get('orphan_trial_processes'))}; trial curves differing from the uninterrupted "
        f"calibration's: {', '.join(r.get('trial_curves_differing') or []) or 'none'}.\n"])


STEPS = [
    ("fuzz", "fuzz", "Fuzzing of the input readers",
     f"each of the {', '.join(READERS[t] for t in FUZZ_TARGETS)} fuzzed ≥ {FUZZ_SECONDS // 60} min, 0 crashes",
     judge_fuzz, section_fuzz),
    ("soak", "soak", "Soak run",
     f"a 2-D water-and-soil run ≥ {SOAK_SECONDS // 60} min, VmRSS sampled every {SOAK_INTERVAL} s within "
     f"±{SOAK_TOLERANCE_PCT:g} % of the first-minute sample after the first minute", judge_soak, section_soak),
    ("kill_resume", "kill", "Kill and resume",
     f"a UCT SIGKILLed {KILLS} times at random moments and resumed, ending bitwise identical to an "
     "uninterrupted run", judge_kill, section_kill),
    ("calibration_resume", "calibrate", "Calibration killed during a trial",
     "resumed with no finished trial run again and the same answer (fitted parameters, q_u)",
     judge_calibration, section_calibration),
]


def main():
    records = sys.argv[1] if len(sys.argv) > 1 else "docs/reliability"
    out_path = sys.argv[2] if len(sys.argv) > 2 else "docs/RELIABILITY.md"
    summary, unmet, sections = [], [], []
    for name, step, title, criterion, judge, section in STEPS:
        r, missing = load(records, name)
        body = [f"## {title}\n", f"Criterion: {criterion}.\n"]
        if r is None:
            result = f"**MISSING**: {missing}"
            unmet.append(f"{title}: no record ({missing}; run `scripts/reliability-evidence.sh --steps {step}`)")
            body.append(f"{result}.\n")
        else:
            fails, notes = judge(r)
            result = verdict(fails)
            if fails:
                unmet.append(f"{title}: " + "; ".join(fails))
            body += [f"Result: {result if fails else '**PASS**'}\n", provenance(r), section(r)]
            if notes:
                body.append("Notes: " + "; ".join(notes) + ".\n")
        summary.append([title, criterion, f"`{name}.json`" + (f" ({r.get('date')})" if r else ""), result])
        sections.append("\n".join(body))

    doc = ["# Reliability evidence\n",
           "*Generated — do not edit.* Written by `scripts/gen-reliability.py` from the records in "
           f"`{records}/` (one JSON file per step), which `scripts/reliability-evidence.sh` writes and then "
           "regenerates this file. The full evidence (issue 40, items 4 and 6; about 80 minutes on 2 "
           "cores): `scripts/reliability-evidence.sh`; one step: `--steps fuzz|soak|kill|calibrate`; this "
           "document alone from the records as they are: `python3 scripts/gen-reliability.py`.\n"]
    if unmet:
        doc.append("**Not met or not shown:**\n\n" + "\n".join(f"- {u}" for u in unmet) + "\n")
    else:
        doc.append("**Every criterion is met.**\n")
    doc.append(table(["step", "criterion", "record", "result"], summary))
    doc += sections
    text = "\n".join(doc)
    os.makedirs(os.path.dirname(out_path) or ".", exist_ok=True)
    with open(out_path, "w") as f:
        f.write(text)
    print(f"gen-reliability: wrote {out_path} ({len(unmet)} criteria not met or not shown)", file=sys.stderr)


if __name__ == "__main__":
    main()
