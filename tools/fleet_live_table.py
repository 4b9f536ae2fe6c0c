#!/usr/bin/env python3
"""The table of tools/fleet_live_study.sh: `uabs live` fleets over one Bologna stream.

    python3 tools/fleet_live_table.py ARCHIVE [--from-window 10] [--out summary.md]

ARCHIVE/<U>-<MODE>/seed_<s>/ holds one run's live.json and live/*.jsonl (U UABS,
fleet.learning = MODE). Per run and method, the score is the fleet's packets per window
normalised to 300 s over the windows w >= --from-window (tools/live_summary.py's scores:
live/tasks.jsonl, every method replayed on the same windows). Printed:
  1. per configuration and method: mean +- std over the seeds, and per UABS (/ U);
  2. the deployed CoMPS fleet as flown: packets, the fraction of ground-user steps served
     (windows.jsonl "served"; for U = 1 its "coverage": one UABS serves every user it
     covers, so the two are the same), packets per UABS, separation hovers per window;
  3. paired sign-flip comparisons over the seeds both ran: each U against the next smaller
     (and U = 1) for CoMPS, transfer RL and greedy, independent learning; every other
     learning mode against U = 1 for CoMPS and transfer RL; and at each U with several
     modes, every pair of learning modes for CoMPS and for transfer RL;
  4. inside each configuration, CoMPS against transfer RL, hover, greedy and centroid.
Only seeds present in both configurations of a comparison are paired; a configuration
with fewer seeds than the others says so.
"""
import argparse
import os
import re
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import live_summary as ls  # noqa: E402

LABELS = {"comps": "CoMPS", "transfer": "transfer RL", "conventional": "conventional RL", "greedy": "greedy",
          "hover": "hover", "random": "random", "centroid": "centroid"}


def load(archive):
    """{(U, mode): {seed: run}} of every finished run folder."""
    configs = {}
    for name in sorted(os.listdir(archive)):
        m = re.fullmatch(r"(\d+)-(independent|pooled|federated)", name)
        if not m:
            continue
        runs = {}
        for seed_dir in sorted(os.listdir(os.path.join(archive, name))):
            state = os.path.join(archive, name, seed_dir)
            if os.path.exists(os.path.join(state, "live.json")):
                run = ls.load_run(state)
                runs[run["seed"]] = run
        if runs:
            configs[(int(m.group(1)), m.group(2))] = runs
    return configs


def score(run, method, first):
    if not run["tasks"] or method not in run["tasks"][0]["methods"]:
        return None  # a run without this method
    s = ls.scores(run, method, first)
    return statistics.fmean(s) if s else None


def flown(run, first):
    """The deployed fleet as flown: packets per 300 s, served fraction, separation hovers per window."""
    ws = [w for w in run["windows"].values() if w["window"] >= first and w["steps"] > 0]
    if not ws:
        return None
    packets = statistics.fmean(ls.per_300s(w["packets"], w["steps"]) for w in ws)
    served = statistics.fmean(w.get("served", w["coverage"]) for w in ws)
    held = statistics.fmean(w.get("separation_hovers", 0) for w in ws)
    return packets, served, held


def fmt(xs, scale=1.0, digits=1):
    if not xs:
        return "-"
    mu, sd = ls.mean_std([x / scale for x in xs])
    return "%.*f +- %.*f" % (digits, mu, digits, sd)


def by_seed(runs, method, first):
    """{seed: score} of `method` in a configuration's runs."""
    out = {}
    for s, run in runs.items():
        x = score(run, method, first)
        if x is not None:
            out[s] = x
    return out


def methods_table(configs, first):
    out = ["| U | learning | seeds | method | packets/window (fleet) | per UABS |", "|---|---|---|---|---|---|"]
    for (U, mode), runs in sorted(configs.items()):
        names = [m["name"] for m in next(iter(runs.values()))["methods"]]
        for m in names:
            xs = [x for x in (score(r, m, first) for r in runs.values()) if x is not None]
            out.append("| %d | %s | %d | %s | %s | %s |" % (U, mode, len(xs), LABELS.get(m, m), fmt(xs), fmt(xs, U)))
    return out


def flown_table(configs, first):
    out = ["| U | learning | seeds | CoMPS flown: packets/window | served fraction | per UABS | separation hovers/window |",
           "|---|---|---|---|---|---|---|"]
    for (U, mode), runs in sorted(configs.items()):
        f = [x for x in (flown(r, first) for r in runs.values()) if x is not None]
        out.append("| %d | %s | %d | %s | %s | %s | %s |" % (
            U, mode, len(f), fmt([x[0] for x in f]), fmt([x[1] for x in f], digits=3),
            fmt([x[0] for x in f], U), fmt([x[2] for x in f])))
    return out


def comparisons(configs, first):
    out = list(ls.PAIRED_HEADER)
    sizes = sorted(U for (U, mode) in configs if mode == "independent")
    for k, U in enumerate(sizes[1:], 1):
        for V in sorted({sizes[k - 1], sizes[0]}):
            for m in ("comps", "transfer", "greedy"):
                out.append(ls.paired_row("%s: U = %d minus U = %d" % (LABELS[m], U, V),
                                         by_seed(configs[(U, "independent")], m, first),
                                         by_seed(configs[(V, "independent")], m, first)))
    base = sizes[0] if sizes else None
    for (U, mode) in sorted(configs):  # the other learning modes against the smallest fleet
        if mode == "independent" or base is None or U == base:
            continue
        for m in ("comps", "transfer"):
            out.append(ls.paired_row("%s: U = %d %s minus U = %d" % (LABELS[m], U, mode, base),
                                     by_seed(configs[(U, mode)], m, first),
                                     by_seed(configs[(base, "independent")], m, first)))
    for U in sorted({U for (U, _) in configs}):
        modes = [mode for (V, mode) in sorted(configs) if V == U]
        for i, a in enumerate(modes):
            for b in modes[i + 1:]:
                for m in ("comps", "transfer"):
                    out.append(ls.paired_row("%s, U = %d: %s minus %s" % (LABELS[m], U, a, b),
                                             by_seed(configs[(U, a)], m, first), by_seed(configs[(U, b)], m, first)))
    return out


def within(configs, first):
    """CoMPS against transfer RL and the references inside each configuration (the same windows)."""
    out = list(ls.PAIRED_HEADER)
    for (U, mode), runs in sorted(configs.items()):
        for m in ("transfer", "hover", "greedy", "centroid"):
            out.append(ls.paired_row("U = %d %s: CoMPS minus %s" % (U, mode, LABELS[m]),
                                     by_seed(runs, "comps", first), by_seed(runs, m, first)))
    return out


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("archive")
    p.add_argument("--from-window", type=int, default=10)
    p.add_argument("--out")
    a = p.parse_args(argv)
    configs = load(a.archive)
    if not configs:
        sys.exit("fleet_live_table: no finished run under %s" % a.archive)
    first = a.from_window
    out = ["Packets per window (per 300 s), windows w >= %d, mean +- std over seeds; one run per "
           "(configuration, seed) on the same stream." % first, ""]
    out += methods_table(configs, first) + [""] + flown_table(configs, first) + [""] + comparisons(configs, first)
    out += [""] + within(configs, first)
    ls.emit(out, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
