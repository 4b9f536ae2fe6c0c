#!/usr/bin/env python3
"""Few-shot curves of uabs runs with the held-out evaluation (heldout.tasks > 0).

  plot_heldout.py LABEL=RUN_DIR [LABEL=RUN_DIR ...] --out PNG [--title T]

One row per run (e.g. one per state encoder), one column per stream position i of
heldout.after: packets of the scored episode after n REINFORCE episodes on unseen tasks
versus n, one line per learner. Per seed the value is the mean over the held-out tasks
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


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="LABEL=RUN_DIR")
    ap.add_argument("--out", required=True, help="the PNG to write")
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    runs = [r.split("=", 1) for r in args.runs]
    if any(len(r) != 2 for r in runs):
        sys.exit("plot_heldout.py: give every run as LABEL=RUN_DIR")
    configs = [load(os.path.join(d, "config.json")) for _, d in runs]
    after = configs[0]["heldout"]["after"]
    fig, axes = plt.subplots(len(runs), len(after), figsize=(3.2 * len(after), 2.8 * len(runs)),
                             squeeze=False, sharey="row")
    for row, ((label, run_dir), config) in enumerate(zip(runs, configs)):
        seeds = config["experiment"]["seeds"]
        for info in run_methods(run_dir):
            if not info["learns"]:
                continue
            cells = per_seed(run_dir, info["name"], seeds)
            for col, i in enumerate(after):
                ns = sorted(n for (a, n) in cells if a == i)
                if not ns:
                    continue
                values = [cells[(i, n)] for n in ns]
                ax = axes[row][col]
                ax.plot(ns, [sum(v) / len(v) for v in values], "o-", color=info["colour"], markersize=3,
                        label="%s (%d seeds)" % (info["label"], min(len(v) for v in values)))
                ax.fill_between(ns, [percentile(v, 0.1) for v in values], [percentile(v, 0.9) for v in values],
                                color=info["colour"], alpha=0.18, linewidth=0)
        for col, i in enumerate(after):
            ax = axes[row][col]
            ax.set_title("%s: after stream task i = %d" % (label, i), fontsize=8)
            ax.set_xlabel("n: REINFORCE episodes on the unseen task", fontsize=7)
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3)
        axes[row][0].set_ylabel("packets in episode n + 1\n(mean over %d held-out tasks)" % config["heldout"]["tasks"],
                                fontsize=7)
    axes[0][0].legend(fontsize=6, loc="best")
    fig.text(0.01, 0.005, "lines: mean over seeds; bands: 10th to 90th percentile over seeds", fontsize=7, color="0.35")
    if args.title:
        fig.suptitle(args.title, fontsize=9)
    fig.tight_layout(rect=(0, 0.02, 1, 0.97 if args.title else 1))
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=120)
    print("wrote", args.out)


if __name__ == "__main__":
    main()
