#!/usr/bin/env python3
"""Figure of tools/fleet_live_study.sh: fleets of U UABS flown by `uabs live` over one stream.

    /usr/bin/python3 tools/plot_fleet_live.py ARCHIVE --out docs/figures/fleet_live [--from-window 10]

Left: the deployed CoMPS fleet's packets per window (per 300 s) against the window index, one
line per configuration (U, fleet.learning), the mean over the seeds it ran. Right: packets
per window over the windows w >= --from-window against U, mean +- std over seeds, for
CoMPS, transfer RL, greedy, hover and centroid (independent learning; the other modes as markers
beside U). Writes OUT.png and OUT.json (the plotted numbers).
"""
import argparse
import json
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fleet_live_table as flt  # noqa: E402
import live_summary as ls  # noqa: E402

METHODS = [("comps", "CoMPS", "C3", "-"), ("transfer", "transfer RL", "C0", "-"), ("greedy", "greedy", "C2", "--"),
           ("hover", "hover", "C7", "--"), ("centroid", "centroid", "C1", ":")]
MODE_MARKERS = {"independent": "o", "pooled": "s", "federated": "^"}


def curve(runs):
    """Mean over the seeds of the flown packets per window, by window index."""
    by_window = {}
    for run in runs.values():
        for w in run["windows"].values():
            if w["steps"] > 0:
                by_window.setdefault(w["window"], []).append(ls.per_300s(w["packets"], w["steps"]))
    xs = sorted(by_window)
    return xs, [statistics.fmean(by_window[x]) for x in xs]


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("archive")
    p.add_argument("--out", required=True)
    p.add_argument("--from-window", type=int, default=10)
    a = p.parse_args(argv)
    configs = flt.load(a.archive)
    if not configs:
        sys.exit("plot_fleet_live: no finished run under %s" % a.archive)
    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 4.8))
    dump = {"curves": {}, "by_u": {}}
    for (U, mode), runs in sorted(configs.items()):
        xs, ys = curve(runs)
        label = "U = %d, %s (%d seeds)" % (U, mode, len(runs))
        left.plot(xs, ys, marker=MODE_MARKERS[mode], markersize=3, label=label)
        dump["curves"][label] = [xs, ys]
    left.set_xlabel("window (300 s each)")
    left.set_ylabel("packets per window, CoMPS fleet as flown")
    left.legend(fontsize=8)
    for k, (method, label, colour, style) in enumerate(METHODS):
        for mode, marker in MODE_MARKERS.items():
            pts = []
            for (U, m), runs in sorted(configs.items()):
                if m != mode:
                    continue
                xs = [x for x in (flt.score(r, method, a.from_window) for r in runs.values()) if x is not None]
                if xs:
                    pts.append((U, ls.mean_std(xs)))
            if not pts:
                continue
            shift = {"independent": 0.0, "pooled": 0.08, "federated": 0.16}[mode]
            us = [u + shift for u, _ in pts]
            right.errorbar(us, [m for _, (m, _) in pts], yerr=[s for _, (_, s) in pts], color=colour,
                           linestyle=style if mode == "independent" else "none", marker=marker, capsize=3,
                           label=label if mode == "independent" else None)
            dump["by_u"]["%s/%s" % (method, mode)] = pts
    right.set_xticks(sorted({U for (U, _) in configs}))
    right.set_xlabel("U (UABS in the fleet); pooled and federated beside U")
    right.set_ylabel("packets per window, w >= %d" % a.from_window)
    right.legend(fontsize=8)
    fig.suptitle("Fleets over Bologna joined, uabs live (tools/fleet_live_study.sh)")
    fig.tight_layout()
    fig.savefig(a.out + ".png", dpi=120)
    with open(a.out + ".json", "w") as f:
        json.dump(dump, f, indent=1)
    print(a.out + ".png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
