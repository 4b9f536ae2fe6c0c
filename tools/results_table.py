#!/usr/bin/env python3
"""The tables of docs/results.md "When does CoMPS beat transfer RL?" from run folders.

  results_table.py SCENARIO/ENCODER=RUN_DIR [...]

Prints three Markdown tables, one row per run, in the order given:
  1. packets/episode over tasks i >= skip (summary.json): CoMPS, transfer RL, conventional
     RL (mean +- std over seeds), CoMPS minus transfer paired by seed, wins, sign-flip p;
  2. the held-out evaluation (summary.json "heldout"): packets after n episodes on unseen
     tasks from the initialisation after the last stream position of heldout.after, per
     learner, and CoMPS minus transfer with its sign-flip p;
  3. within-task adaptation: packets of episodes 1-5 and 46-50 (first and last five of
     N = 50) of tasks i >= skip per learner, mean over tasks and seeds (episodes.jsonl);
  4. time: wall seconds per (seed, method) pair per learner (summary.json), and the run's
     whole-process CPU and wall seconds (process_cpu.txt in the run folder, when present:
     "cpu_s=... wall_s=...", sampled from /proc while the run went).
"""
import json
import os
import sys

LEARNERS = ["comps", "transfer", "conventional"]


def load(path):
    with open(path) as f:
        return json.load(f)


def pm(cell):
    return "%.1f +- %.1f" % (cell["mean"], cell["std"])


def early_late(run_dir, method, skip, summary):
    """Mean packets of the first and of the last five episodes of tasks i >= skip, over
    tasks and seeds, or None when the method has no episodes.jsonl."""
    first, last = [], []
    n = summary["episodes"]
    for seed in range(1000):
        path = os.path.join(run_dir, method, "seed_%d" % seed, "episodes.jsonl")
        if not os.path.exists(path):
            continue
        with open(path) as f:
            for line in f:
                e = json.loads(line)
                if e["task"] >= skip and e["episode"] < 5:
                    first.append(e["packets"])
                elif e["task"] >= skip and e["episode"] >= n - 5:
                    last.append(e["packets"])
    return (sum(first) / len(first), sum(last) / len(last)) if first and last else None


def main():
    runs = [a.split("=", 1) for a in sys.argv[1:]]
    if not runs or any(len(r) != 2 for r in runs):
        sys.exit(__doc__)
    summaries = [(label, d, load(os.path.join(d, "summary.json"))) for label, d in runs]

    skip = summaries[0][2].get("skip_tasks", 10)
    print("| scenario / encoder | CoMPS | transfer RL | conventional RL | CoMPS - transfer | CoMPS wins | sign-flip p |")
    print("|---|---|---|---|---|---|---|")
    for label, _, s in summaries:
        m = s["methods"]
        p = s["paired"].get("comps_vs_transfer")
        cells = [pm(m[k]["tasks_from_skip"]) if k in m else "not run" for k in LEARNERS]
        tail = (["%+.1f" % p["mean_difference"], "%d/%d" % (p["comps_wins"], p["seeds"]), "%.3f" % p["p_value_sign_flip"]]
                if p else ["-", "-", "-"])
        print("| %s | %s |" % (label, " | ".join(cells + tail)))
    print("\n(packets/episode, tasks i >= %d, mean +- std over seeds)\n" % skip)

    print("| scenario / encoder | after task i | n | CoMPS | transfer RL | conventional RL | CoMPS - transfer | CoMPS wins | sign-flip p |")
    print("|---|---|---|---|---|---|---|---|---|")
    for label, _, s in summaries:
        h = s.get("heldout")
        if not h:
            continue
        last = max(r["after_task"] for r in h["rows"])
        for n in sorted({r["episodes_n"] for r in h["rows"]}):
            row = {r["method"]: r for r in h["rows"] if r["after_task"] == last and r["episodes_n"] == n}
            p = [q for q in h["paired"] if q["comparison"] == "comps_vs_transfer" and q["after_task"] == last
                 and q["episodes_n"] == n]
            cells = [pm(row[k]) if k in row else "-" for k in LEARNERS]
            tail = (["%+.1f" % p[0]["mean_difference"], "%d/%d" % (p[0]["comps_wins"], p[0]["seeds"]),
                     "%.3f" % p[0]["p_value_sign_flip"]] if p else ["-", "-", "-"])
            print("| %s | %d | %d | %s |" % (label, last, n, " | ".join(cells + tail)))

    print("\n| scenario / encoder | CoMPS episodes 1-5 / 46-50 | transfer RL | conventional RL |")
    print("|---|---|---|---|")
    for label, d, s in summaries:
        cells = []
        for k in LEARNERS:
            e = early_late(d, k, skip, s)
            cells.append("%.0f / %.0f" % e if e else "-")
        print("| %s | %s |" % (label, " | ".join(cells)))

    print("\n| scenario / encoder | wall s/pair: CoMPS | transfer RL | conventional RL | CoMPS / transfer | "
          "whole run: CPU s | wall s |")
    print("|---|---|---|---|---|---|---|")
    for label, d, s in summaries:
        m = s["methods"]
        cells = ["%.1f" % m[k]["wall_seconds_per_pair"] if k in m else "-" for k in LEARNERS]
        cells.append("%.0f x" % (m["comps"]["wall_seconds_per_pair"] / m["transfer"]["wall_seconds_per_pair"])
                     if "comps" in m and "transfer" in m else "-")
        cpu = wall = "-"
        path = os.path.join(d, "process_cpu.txt")
        if os.path.exists(path):
            kv = dict(x.split("=") for x in open(path).read().split())
            cpu, wall = kv["cpu_s"], kv["wall_s"]
        print("| %s | %s | %s | %s |" % (label, " | ".join(cells), cpu, wall))


if __name__ == "__main__":
    main()
