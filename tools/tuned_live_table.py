#!/usr/bin/env python3
"""Issue 19's online table: every learner at its tuned settings over the Bologna day stream.

    python3 tools/tuned_live_table.py ARCHIVE [--from-window 10] [--max-users G] [--out summary.md]
        [--study docs/results/tune/urban]

ARCHIVE is what tools/tune/tuned_live.sh keeps: ARCHIVE/<learner>/seed_<s>/ one `uabs live`
run with that learner deployed at its tuned settings (conventional|transfer|comps x
reinforce|ppo), ARCHIVE/references/seed_<s>/ hover deployed with greedy, random and
centroid replayed. Runs of one seed must have flown the same windows (window index, steps,
SUMO clock, ground users): the script checks it and stops naming the two runs otherwise.
Per run, the score is the deployed method's packets per window normalised to 300 s over
the windows w >= --from-window (tools/live_summary.py); --max-users G keeps only the windows
whose mean number of ground users is at most G (30: the paper's range, where C_max rarely binds). Printed: per learner and reference
mean +- std over seeds and the fraction of greedy (ratio of means over the seeds both
ran); paired by seed: each CoMPS minus each transfer RL, the best CoMPS minus the best
transfer RL (best of a learner's two task phases by the tuning score on seeds 100-102,
tools/tune.py's winners over --study, never chosen on seeds 0-9), the best CoMPS minus
hover, every learner minus hover, with exact sign-flip p; and the learner's seconds per
window (median) per learner.
"""
import argparse
import os
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import live_summary as ls  # noqa: E402
import tune  # noqa: E402

LEARNERS = ["conventional-reinforce", "transfer-reinforce", "comps-reinforce", "conventional-ppo", "transfer-ppo",
            "comps-ppo"]
REFERENCES = ["greedy", "hover", "random", "centroid"]


def fail(msg):
    sys.exit("tuned_live_table: " + msg)


def load(archive):
    """{name: {seed: run}} for the learners and the references found."""
    out = {}
    for name in LEARNERS + ["references"]:
        folder = os.path.join(archive, name)
        if not os.path.isdir(folder):
            continue
        runs = {}
        for d in sorted(os.listdir(folder)):
            state = os.path.join(folder, d)
            if os.path.exists(os.path.join(state, "live.json")):
                run = ls.load_run(state)
                runs[run["seed"]] = run
        out[name] = runs
    return out


def window_key(w):
    return (w["window"], w["steps"], w["sim_begin_s"], w["ground_users"]["mean"])


def check_same_windows(runs):
    by_seed = {}
    for name, seeds in runs.items():
        for s, run in seeds.items():
            by_seed.setdefault(s, []).append((name, [window_key(w) for _, w in sorted(run["windows"].items())]))
    for s, named in by_seed.items():
        first_name, first = named[0]
        for name, keys in named[1:]:
            if keys != first:
                fail("seed %s: %s and %s flew other windows" % (s, first_name, name))


def values(runs, name, method, first):
    """{seed: score} of `method` in the runs of `name`."""
    out = {}
    for s, run in runs.get(name, {}).items():
        sc = ls.scores(run, method, first)
        if sc:
            out[s] = statistics.fmean(sc)
    return out


def best_of(winners, method):
    scored = [(winners[n]["score"], n) for n in LEARNERS if n.startswith(method + "-") and n in winners]
    return max(scored)[1] if scored else None


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("archive")
    p.add_argument("--from-window", type=int, default=10)
    p.add_argument("--max-users", type=float, help="only the windows with at most G ground users on average")
    p.add_argument("--out")
    p.add_argument("--study", default=os.path.join(HERE, "..", "docs", "results", "tune", "urban"))
    a = p.parse_args(argv)
    runs = load(a.archive)
    if not runs:
        fail("no run under %s" % a.archive)
    check_same_windows(runs)
    ls.MAX_USERS[0] = a.max_users
    first = a.from_window
    v = {n: values(runs, n, n.split("-")[0], first) for n in LEARNERS}
    v.update({r: values(runs, "references", r, first) for r in REFERENCES})
    greedy = v["greedy"]
    users = "" if a.max_users is None else " with at most %g ground users on average" % a.max_users
    out = ["Packets per window (per 300 s), windows w >= %d%s; mean +- std over seeds; every learner deployed in a run "
           "of its own at its tuned settings, the references in one run; paired by seed." % (first, users), "",
           "| method | seeds | packets/window | fraction of greedy | learner s/window (median) |", "|---|---|---|---|---|"]
    for n in LEARNERS + REFERENCES:
        xs = v[n]
        if not xs:
            out.append("| %s | 0 | not run yet | | |" % n)
            continue
        mu, sd = ls.mean_std(list(xs.values()))
        both = sorted(set(xs) & set(greedy))
        frac = "%.3f" % (statistics.fmean(xs[s] for s in both) / statistics.fmean(greedy[s] for s in both)) if both else "-"
        learner = [t["learner_s"] for r in runs.get(n, {}).values() for t in r["tasks"]]
        out.append("| %s | %d | %.1f +- %.1f | %s | %s |" % (n, len(xs), mu, sd, frac,
                                                           "%.1f" % statistics.median(learner) if learner else "-"))
    winners = tune.winners(tune.read_rows(a.study))
    out += [""] + ls.PAIRED_HEADER
    for c in ("comps-reinforce", "comps-ppo"):
        for t in ("transfer-reinforce", "transfer-ppo"):
            out.append(ls.paired_row("%s - %s" % (c, t), v[c], v[t]))
    bc, bt = best_of(winners, "comps"), best_of(winners, "transfer")
    if bc and bt:
        out.append(ls.paired_row("best CoMPS (%s) - best transfer (%s)" % (bc, bt), v[bc], v[bt]))
        out.append(ls.paired_row("best CoMPS (%s) - hover" % bc, v[bc], v["hover"]))
    for n in LEARNERS:
        out.append(ls.paired_row("%s - hover" % n, v[n], v["hover"]))
    ls.emit(out, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
