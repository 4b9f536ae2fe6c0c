#!/usr/bin/env python3
"""Few-shot curves of uabs runs with the held-out evaluation (heldout.tasks > 0).

  plot_heldout.py LABEL=RUN_DIR[,RUN_DIR...] [LABEL=...] --out PNG [--title T]

One row per LABEL (e.g. one per state encoder), one column per stream position i of
heldout.after: packets of the scored episode after n episodes of the learner's own
task-phase learner (reinforce.task_phase) on unseen tasks versus n, one line per learner.
A row may join several runs (e.g. the tuned runs, one per learner and task phase): their
heldout.after and heldout.tasks must agree; a learner's line (colour) then names its task phase
(line style). Per seed the value is the mean over the held-out tasks
(as in summary.json's "heldout"); lines are the mean over seeds, bands the 10th to 90th
percentile over seeds, so a band never leaves the values the seeds really took.
Everything is read from the pairs' heldout.jsonl and the run's config.json.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_results import load, percentile, read_jsonl, run_methods  # noqa: E402


def per_seed(run_dir, method, seeds):
    """{(after_task, n): [per-seed mean over the held-out tasks]} of one method."""
    cells = {}
    for seed in seeds:
        path = os.path.join(run_dir, method, "seed_%d" % seed, "heldout.jsonl")
        if not os.path.exists(path) or not os.path.exists(os.path.join(os.path.dirname(path), "done.json")):
            continue
        by_key = {}
        for r in read_jsonl(path):
            by_key.setdefault((r["after_task"], r["episodes_n"]), []).append(r["packets"])
        for key, packets in by_key.items():
            cells.setdefault(key, []).append(sum(packets) / len(packets))
    return cells


STYLES = ("o-", "s--", "^:", "d-.")
PHASE_NAMES = {"reinforce": "REINFORCE", "ppo": "PPO"}


def phase_of(config):
    """The run's task-phase learner (reinforce.task_phase; REINFORCE when the key is absent)."""
    return config.get("reinforce", {}).get("task_phase", "reinforce")


def parse_row(arg):
    """LABEL=RUN_DIR[,RUN_DIR...] -> (label, [(run_dir, config)])."""
    label, sep, dirs = arg.partition("=")
    if not sep or not dirs:
        sys.exit("plot_heldout.py: give every row as LABEL=RUN_DIR[,RUN_DIR...], not %r" % arg)
    runs = []
    for d in dirs.split(","):
        path = os.path.join(d, "config.json")
        if not os.path.exists(path):
            sys.exit("plot_heldout.py: %s has no config.json" % d)
        runs.append((d, load(path)))
    return label, runs


def plot_run(axes_row, after, run_dir, config, style, name_phase, dump):
    """One line (mean over seeds) and band (10th to 90th percentile) per learner and column;
    dump[name][str(i)] gets the plotted [ns, means, p10, p90, style]."""
    seeds = config["experiment"]["seeds"]
    for info in run_methods(run_dir):
        if not info["learns"]:
            continue
        cells = per_seed(run_dir, info["name"], seeds)
        name = "%s, %s" % (info["label"], PHASE_NAMES.get(phase_of(config), phase_of(config))) if name_phase \
            else info["label"]
        for col, i in enumerate(after):
            ns = sorted(n for (a, n) in cells if a == i)
            if not ns:
                continue
            values = [cells[(i, n)] for n in ns]
            means = [sum(v) / len(v) for v in values]
            low, high = [percentile(v, 0.1) for v in values], [percentile(v, 0.9) for v in values]
            dump.setdefault(name, {})[str(i)] = [ns, means, low, high, style]
            ax = axes_row[col]
            ax.plot(ns, means, style, color=info["colour"], markersize=3,
                    label="%s (%d seeds)" % (name, min(len(v) for v in values)))
            ax.fill_between(ns, low, high, color=info["colour"], alpha=0.12, linewidth=0)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="LABEL=RUN_DIR")
    ap.add_argument("--out", required=True, help="the PNG to write")
    ap.add_argument("--title", default="")
    ap.add_argument("--dump", help="also write the plotted lines as JSON: {row label: {line: {i: [ns, means, p10, p90, style]}}}")
    args = ap.parse_args()
    rows = [parse_row(r) for r in args.runs]
    after = rows[0][1][0][1]["heldout"]["after"]
    fig, axes = plt.subplots(len(rows), len(after), figsize=(3.2 * len(after), 2.8 * len(rows)),
                             squeeze=False, sharey="row")
    dump = {}
    for row, (label, runs) in enumerate(rows):
        phases = sorted({phase_of(c) for _, c in runs})
        for run_dir, config in runs:
            style = STYLES[phases.index(phase_of(config)) % len(STYLES)]
            if config["heldout"]["after"] != after:
                sys.exit("plot_heldout.py: %s has heldout.after %s, the first run %s"
                         % (run_dir, config["heldout"]["after"], after))
            plot_run(axes[row], after, run_dir, config, style, len(runs) > 1, dump.setdefault(label, {}))
        tasks = {c["heldout"]["tasks"] for _, c in runs}
        if len(tasks) != 1:
            sys.exit("plot_heldout.py: the runs of row %s hold out different numbers of tasks %s" % (label, tasks))
        for col, i in enumerate(after):
            ax = axes[row][col]
            ax.set_title("%s: after stream task i = %d" % (label, i), fontsize=8)
            ax.set_xlabel("n: %s episodes on the unseen task" % " or ".join(PHASE_NAMES.get(p, p) for p in phases),
                          fontsize=7)
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3)
        axes[row][0].set_ylabel("packets in episode n + 1\n(mean over %d held-out tasks)" % tasks.pop(), fontsize=7)
        axes[row][0].legend(fontsize=6, loc="best")
    fig.text(0.01, 0.005, "lines: mean over seeds; bands: 10th to 90th percentile over seeds", fontsize=7, color="0.35")
    if args.title:
        fig.suptitle(args.title, fontsize=9)
    fig.tight_layout(rect=(0, 0.02, 1, 0.97 if args.title else 1))
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=120)
    if args.dump:
        with open(args.dump, "w") as f:
            json.dump(dump, f, indent=1)
    print("wrote", args.out)


if __name__ == "__main__":
    main()
