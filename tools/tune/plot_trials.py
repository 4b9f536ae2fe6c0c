#!/usr/bin/env python3
"""Every trial of a tuning study (tools/tune.py's trials.jsonl), one panel per learner.

    plot_trials.py STUDY --out PNG [--title T] [--dump JSON]

STUDY is a study folder with trials.jsonl (docs/results/tune/<space>). Each scored trial is
a point: x its eta (reinforce.learning_rate, log scale), y its score (mean packets per
episode over tasks i >= 10 on the tuning seeds); colour its optimizer (reinforce.optimizer.kind),
marker its returns (reinforce.returns: raw or normalized); the learner's winner
(tools/tune.py's winners) is ringed. --dump writes the plotted points as
{learner: [[eta, score, optimizer, returns, trial], ...]} and the winners as
{"winners": {learner: trial}}.
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import tune  # noqa: E402  (the study's winners)

COLOURS = {"sgd": "tab:blue", "adam": "tab:red"}
MARKERS = {"raw": "o", "normalized": "s"}


def read_trials(study):
    path = os.path.join(study, "trials.jsonl")
    if not os.path.exists(path):
        sys.exit("plot_trials.py: %s has no trials.jsonl" % study)
    rows = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                r = json.loads(line)
                r["score"] = float(r["score"])
                rows.append((r["learner"], int(r["trial"]), float(r["keys"]["reinforce.learning_rate"]),
                             r["score"], r["keys"].get("reinforce.optimizer.kind", "sgd"),
                             r["keys"].get("reinforce.returns", "raw"), r))
            except (ValueError, KeyError, TypeError) as e:
                sys.exit("plot_trials.py: %s line %d: %s" % (path, n, e))
    return [r for r in rows if math.isfinite(r[3])]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    ap.add_argument("--dump")
    a = ap.parse_args()
    rows = read_trials(a.study)
    learners = sorted({r[0] for r in rows}, key=lambda n: (n.split("-")[1], n))
    if not learners:
        sys.exit("plot_trials.py: no scored trial in %s" % a.study)
    cols = 3
    fig, axes = plt.subplots(math.ceil(len(learners) / cols), cols, figsize=(4.2 * cols, 3.2 * math.ceil(len(learners) / cols)),
                             squeeze=False, sharey=True)
    best_of = tune.winners([r[6] for r in rows])
    dump = {"winners": {}}
    for k, learner in enumerate(learners):
        ax = axes[k // cols][k % cols]
        mine = [r for r in rows if r[0] == learner]
        best = next(r for r in mine if r[6] is best_of[learner])
        dump["winners"][learner] = best[1]
        dump[learner] = [[r[2], r[3], r[4], r[5], r[1]] for r in mine]
        for opt in sorted({r[4] for r in mine}):
            for ret in sorted({r[5] for r in mine}):
                pts = [r for r in mine if r[4] == opt and r[5] == ret]
                if pts:
                    ax.scatter([r[2] for r in pts], [r[3] for r in pts], c=COLOURS.get(opt, "tab:gray"),
                               marker=MARKERS.get(ret, "^"), s=22, alpha=0.8, label="%s, %s returns" % (opt, ret))
        ax.scatter([best[2]], [best[3]], s=140, facecolors="none", edgecolors="k", linewidths=1.2,
                   label="winner (trial %d: %.1f)" % (best[1], best[3]))
        ax.set_xscale("log")
        ax.set_title("%s (%d trials)" % (learner, len(mine)), fontsize=9)
        ax.set_xlabel("eta (reinforce.learning_rate)", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="best")
    for k in range(len(learners), len(axes) * cols):
        axes[k // cols][k % cols].axis("off")
    for row in axes:
        row[0].set_ylabel("score: packets/episode,\ntasks i >= 10, seeds 100-102", fontsize=8)
    if a.title:
        fig.suptitle(a.title, fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.96 if a.title else 1))
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    fig.savefig(a.out, dpi=110)
    if a.dump:
        with open(a.dump, "w") as f:
            json.dump(dump, f, indent=1)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
