#!/usr/bin/env python3
"""Figure of `uabs live` runs (one state folder per seed): every method's packets per window
(normalised to 300 s) against the window index, the mean over seeds with a band from the
10th to the 90th percentile over seeds; reference policies dashed; below, the ground users
in the area per window (mean over seeds).

    /usr/bin/python3 tools/plot_live.py STATE [STATE ...] --out docs/figures/live_bologna
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from live_summary import load_run, per_300s  # noqa: E402
from plot_results import percentile  # noqa: E402


def main(argv):
    out, states = None, []
    it = iter(argv)
    for a in it:
        if a == "--out":
            out = next(it)
        else:
            states.append(a)
    if not states or not out:
        print(__doc__)
        return 2
    runs = [load_run(s) for s in states]
    methods = runs[0]["methods"]
    length = min(max(t["window"] for t in r["tasks"]) + 1 for r in runs)
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    for m in [m for m in methods if m["learns"]] + [m for m in methods if not m["learns"]]:
        xs, mean, lo, hi = [], [], [], []
        for w in range(length):
            vals = [per_300s(t["methods"][m["name"]]["packets"], t["steps"]) for r in runs for t in r["tasks"]
                    if t["window"] == w]
            if len(vals) < len(runs):
                continue
            xs.append(w)
            mean.append(sum(vals) / len(vals))
            lo.append(percentile(vals, 0.1))
            hi.append(percentile(vals, 0.9))
        style = "-" if m["learns"] else "--"
        ax.plot(xs, mean, style, color=m["colour"], label=m["label"], lw=1.6 if m["learns"] else 1.0)
        if m["learns"]:
            ax.fill_between(xs, lo, hi, color=m["colour"], alpha=0.12, lw=0)
    ax.set_ylabel("packets per window (per 300 s)")
    ax.set_title("uabs live on Bologna: %d seeds, mean and 10-90th percentile over seeds" % len(runs))
    ax.legend(fontsize=8, ncol=2)
    ax.grid(alpha=0.3)
    users = []
    for w in range(length):
        vals = [r["windows"][w]["ground_users"]["mean"] for r in runs if w in r["windows"]]
        users.append(sum(vals) / len(vals) if vals else float("nan"))
    ax2.plot(range(length), users, color="black", lw=1.0)
    ax2.set_ylabel("ground users")
    ax2.set_xlabel("window (task) index")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    fig.savefig(out + ".png", dpi=120)
    print("wrote " + out + ".png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
