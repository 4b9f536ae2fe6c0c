#!/usr/bin/env python3
"""Summary of `uabs live` runs, one state folder per seed: every method's packets per window
on the same windows (live/tasks.jsonl), mean +- std over seeds, paired comparisons.

    python3 tools/live_summary.py STATE [STATE ...] [--from-window 10] [--max-users G] [--out summary.md]
    python3 tools/live_summary.py --self-test

Per seed, a method's score is its packets per window normalised to 300 s (a window cut
early by an abrupt change counts in proportion to its steps), averaged over the windows
w >= --from-window. The table gives mean +- std over the seeds; the comparison of the
deployed method against each other gives the per-seed differences (same windows, same
traffic, same seeds: a paired design), how many seeds it wins, and the exact two-sided
sign-flip permutation p-value over the seeds (as docs/results.md). Also: the learner's
seconds per window (median, max), ground users per window, windows skipped.
--max-users G keeps only the windows whose mean ground users in the area are at most G
(e.g. the paper's 15-30: windows where C_max = 10 packets per step does not bind for most
steps); the same windows for every method, as the traffic does not depend on them.
"""
import itertools
import json
import math
import os
import statistics
import sys


def read_jsonl(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def load_run(state):
    live = os.path.join(state, "live")
    tasks = [t for t in read_jsonl(os.path.join(live, "tasks.jsonl")) if not t.get("skipped")]
    windows = {w["window"]: w for w in read_jsonl(os.path.join(live, "windows.jsonl"))}
    path = os.path.join(live, "methods.json")
    if os.path.exists(path):
        with open(path) as f:
            methods = json.load(f)
    else:  # written by builds before methods.json: names from the lines, default colours
        names = list(tasks[0]["methods"]) if tasks else []
        methods = [{"name": n, "label": n, "colour": "C%d" % k, "learns": "learned" in tasks[0]["methods"][n]}
                   for k, n in enumerate(names)]
    with open(os.path.join(state, "live.json")) as f:
        settings = json.load(f)
    return {"tasks": tasks, "windows": windows, "methods": methods, "seed": settings["seed"], "state": state}


def per_300s(packets, steps):
    return packets * 300.0 / steps if steps > 0 else 0.0


MAX_USERS = [None]


def kept(run, t, first):
    if t["window"] < first:
        return False
    g = MAX_USERS[0]
    return g is None or run["windows"].get(t["window"], {}).get("ground_users", {}).get("mean", 0) <= g


def scores(run, method, first):
    return [per_300s(t["methods"][method]["packets"], t["steps"]) for t in run["tasks"] if kept(run, t, first)]


def sign_flip_p(diffs):
    """Exact two-sided sign-flip permutation p-value of the mean of paired differences."""
    n = len(diffs)
    if n == 0:
        return float("nan")
    observed = abs(sum(diffs))
    count = 0
    for signs in itertools.product((1, -1), repeat=n):
        if abs(sum(s * d for s, d in zip(signs, diffs))) >= observed - 1e-12:
            count += 1
    return count / 2 ** n


def paired_row(label, a, b):
    """A Markdown row of A - B paired by seed (a, b: {seed: score}): the seeds both have,
    the mean difference, its std, A's wins and the exact sign-flip p."""
    seeds = sorted(set(a) & set(b))
    if not seeds:
        return "| %s | 0 | - | - | - | - |" % label
    d = [a[s] - b[s] for s in seeds]
    mu, sd = mean_std(d)
    return "| %s | %d | %+.1f | %.1f | %d/%d | %.3f |" % (label, len(d), mu, sd, sum(1 for x in d if x > 0), len(d),
                                                       sign_flip_p(d))


PAIRED_HEADER = ["| comparison (A - B, paired by seed) | seeds | mean difference | std | A wins | sign-flip p |",
                 "|---|---|---|---|---|---|"]


def emit(lines, out=None):
    """Prints the table's lines and, with `out`, writes them there too."""
    text = "\n".join(lines) + "\n"
    if out:
        with open(out, "w") as f:
            f.write(text)
    print(text, end="")


def mean_std(xs):
    """Mean and sample std of any iterable of numbers (nan, nan when empty; std 0 for one)."""
    xs = list(xs)
    if not xs:
        return float("nan"), float("nan")
    return statistics.fmean(xs), (statistics.stdev(xs) if len(xs) > 1 else 0.0)


def summarize(runs, first):
    names = [m["name"] for m in runs[0]["methods"]]
    labels = {m["name"]: m["label"] for m in runs[0]["methods"]}
    deployed = runs[0]["tasks"][0]["deployed"] if runs[0]["tasks"] else names[0]
    per_seed = {m: [statistics.fmean(scores(r, m, first)) for r in runs if scores(r, m, first)] for m in names}
    per_seed_all = {m: [statistics.fmean(scores(r, m, 0)) for r in runs if scores(r, m, 0)] for m in names}
    windows = [len(r["tasks"]) for r in runs]
    out = []
    kept_n = sum(1 for r in runs for t in r["tasks"] if kept(r, t, first))
    out.append("%d seeds (%s), %d-%d windows learned per seed; scores: packets per window (per 300 s), "
               "windows w >= %d%s (%d windows over all seeds)" % (
                   len(runs), ", ".join(str(r["seed"]) for r in runs), min(windows), max(windows), first,
                   "" if MAX_USERS[0] is None else " with at most %g ground users on average" % MAX_USERS[0], kept_n))
    out.append("")
    out.append("| method | packets/window, w >= %d | all windows |" % first)
    out.append("|---|---|---|")
    for m in sorted(names, key=lambda m: -statistics.fmean(per_seed[m]) if per_seed[m] else 0):
        a, b = mean_std(per_seed[m]), mean_std(per_seed_all[m])
        tag = " (deployed, flown live)" if m == deployed else ""
        out.append("| %s%s | %.1f +- %.1f | %.1f +- %.1f |" % (labels[m], tag, a[0], a[1], b[0], b[1]))
    out.append("")
    out.append("| %s vs | mean difference (w >= %d) | std | %s wins | sign-flip p |" % (labels[deployed], first, deployed))
    out.append("|---|---|---|---|---|")
    for m in names:
        if m == deployed:
            continue
        d = [x - y for x, y in zip(per_seed[deployed], per_seed[m])]
        mu, sd = mean_std(d)
        out.append("| %s | %+.1f | %.1f | %d/%d | %.3f |" % (labels[m], mu, sd, sum(1 for x in d if x > 0), len(d),
                                                         sign_flip_p(d)))
    learner = [t["learner_s"] for r in runs for t in r["tasks"]]
    users = [w["ground_users"]["mean"] for r in runs for w in r["windows"].values()]
    skipped = sum(1 for r in runs for t in read_jsonl(os.path.join(r["state"], "live", "tasks.jsonl")) if t.get("skipped"))
    cuts = {}
    for r in runs:
        for w in r["windows"].values():
            cuts[w["cut"]] = cuts.get(w["cut"], 0) + 1
    out.append("")
    out.append("Learner: %.1f s per window median, %.1f s max (all methods of the window together); "
               "ground users in the area: %.1f per step on average (window means from %.1f to %.1f); "
               "windows skipped: %d; window ends: %s." % (
                   statistics.median(learner) if learner else float("nan"), max(learner) if learner else float("nan"),
                   statistics.fmean(users) if users else float("nan"), min(users) if users else float("nan"),
                   max(users) if users else float("nan"), skipped,
                   ", ".join("%s %d" % kv for kv in sorted(cuts.items()))))
    return "\n".join(out) + "\n"


def self_test():
    assert abs(sign_flip_p([1.0] * 10) - 2 / 1024) < 1e-12
    assert sign_flip_p([1.0, -1.0]) == 1.0
    assert per_300s(150, 150) == 300.0
    mu, sd = mean_std([1.0, 3.0])
    assert mu == 2.0 and abs(sd - math.sqrt(2.0)) < 1e-12
    print("live_summary: self-test passed")
    return 0


def main(argv):
    if argv == ["--self-test"]:
        return self_test()
    first, out, states = 10, None, []
    it = iter(argv)
    for a in it:
        if a == "--from-window":
            first = int(next(it))
        elif a == "--out":
            out = next(it)
        elif a == "--max-users":
            MAX_USERS[0] = float(next(it))
        else:
            states.append(a)
    if not states:
        print(__doc__)
        return 2
    text = summarize([load_run(s) for s in states], first)
    if out:
        with open(out, "w") as f:
            f.write(text)
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
