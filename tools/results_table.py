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
  4. cost: CPU seconds per (seed, method) pair per learner, the pair's own thread
     (summary.json cpu_seconds_per_pair: the stream's episodes and updates; and
     heldout_cpu_seconds_per_pair: the held-out evaluation), and wall seconds per pair.

  --cpu SCENARIO/ENCODER=COST_DIR takes a row's CPU seconds from COST_DIR instead: a run of
  the same configuration on fewer seeds or methods (for runs made before the CPU time was
  recorded). Each of its pairs must have the results of the same pair in RUN_DIR, task by
  task and held-out cell by cell, or the script stops: the CPU time is then of the same work.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_summaries import task_lines  # noqa: E402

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


def jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def same_work(run_dir, cost_dir):
    """Stops unless every finished learner pair of cost_dir has run_dir's results for that
    pair: its tasks (compare_summaries.task_lines) and its held-out cells. Returns the seeds
    of the pairs compared."""
    main_tasks, seeds = task_lines(run_dir), set()
    for (method, seed), lines in task_lines(cost_dir).items():
        if method not in LEARNERS or not os.path.exists(os.path.join(cost_dir, method, seed, "done.json")):
            continue
        held = [os.path.join(d, method, seed, "heldout.jsonl") for d in (run_dir, cost_dir)]
        same_held = not os.path.exists(held[1]) or (os.path.exists(held[0]) and jsonl(held[0]) == jsonl(held[1]))
        if lines != main_tasks.get((method, seed)) or not same_held:
            sys.exit("%s: %s/%s differs from %s: not the same work" % (cost_dir, method, seed, run_dir))
        seeds.add(int(seed[len("seed_"):]))
    if not seeds:
        sys.exit("%s: no finished learner pair" % cost_dir)
    return sorted(seeds)


def main():
    args, cpu_dirs = sys.argv[1:], {}
    while "--cpu" in args:
        i = args.index("--cpu")
        if i + 1 >= len(args) or "=" not in args[i + 1]:
            sys.exit(__doc__)
        label, d = args[i + 1].split("=", 1)
        cpu_dirs[label] = d
        del args[i:i + 2]
    runs = [a.split("=", 1) for a in args]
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

    print("\n| scenario / encoder | CPU s/pair: CoMPS | transfer RL | conventional RL | CoMPS / transfer | "
          "held-out evaluation CPU s/pair: CoMPS | transfer RL | conventional RL | seeds timed | wall s/pair: CoMPS | transfer RL |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for label, d, s in summaries:
        m = s["methods"]
        timed = "all" if any(m.get(k, {}).get("cpu_seconds_per_pair") for k in LEARNERS) else "-"
        if label in cpu_dirs:
            timed = "%s (%s)" % (", ".join(map(str, same_work(d, cpu_dirs[label]))), cpu_dirs[label])
            c = load(os.path.join(cpu_dirs[label], "summary.json"))["methods"]
        else:
            c = m

        def cell(k, key):
            v = c.get(k, {}).get(key)
            return "%.1f" % v if v is not None else "-"

        cpu = [cell(k, "cpu_seconds_per_pair") for k in LEARNERS]
        ratio = ("%.0f x" % (c["comps"]["cpu_seconds_per_pair"] / c["transfer"]["cpu_seconds_per_pair"])
                 if c.get("comps", {}).get("cpu_seconds_per_pair") and c.get("transfer", {}).get("cpu_seconds_per_pair")
                 else "-")
        held = [cell(k, "heldout_cpu_seconds_per_pair") for k in LEARNERS]
        wall = ["%.1f" % m[k]["wall_seconds_per_pair"] if k in m else "-" for k in ("comps", "transfer")]
        print("| %s | %s |" % (label, " | ".join(cpu + [ratio] + held + [timed] + wall)))


if __name__ == "__main__":
    main()
