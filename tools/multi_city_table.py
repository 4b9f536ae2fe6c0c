#!/usr/bin/env python3
"""The table of tools/multi_city_study.sh: each city's live packets per window with the
shared initialisation (K = 3 ranks) against the same city flown alone, paired over seeds.

    python3 tools/multi_city_table.py OUT [--from-window 10] [--out OUT/multi_city.md]

Per seed and city, a run's score is the mean over its windows w with from <= w < W (W:
OUT/study.json's windows) of the deployed method's live packets (live/windows.jsonl
`packets`, per 300 s as tools/live_summary.py counts a window cut early). The shared score
is rank r's (OUT/shared/seed_<s>/rank_<r>), the alone score the city's own run
(OUT/alone/seed_<s>/<city>). A seed counts for a city when both runs have a window >= from.
The table gives mean +- std over seeds of each, the paired differences shared - alone, how
many seeds the shared run wins and the exact two-sided sign-flip p-value
(live_summary.sign_flip_p). The pairing is checked: both runs' live.json seeds must be
s + r; windows 0 and 1 (flown before an exchanged theta^0 takes effect) are reported equal
or not, and the seeds whose runs were interrupted (a `stopped` window: after the restart
their windows are no longer aligned). Writes the table to --out, the values to its .json next to it, and prints it.
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from live_summary import mean_std, per_300s, read_jsonl, sign_flip_p  # noqa: E402

LABELS = {"bologna": "Bologna joined", "default": "bundled default", "osm": "OSM city"}


def fail(msg):
    print("multi_city_table: " + msg, file=sys.stderr)
    sys.exit(1)


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail("%s: %s" % (path, e))


def run_windows(state):
    """{window: line} of a state folder; None when it has no windows."""
    lines = read_jsonl(os.path.join(state, "live", "windows.jsonl"))
    return {w["window"]: w for w in lines} or None


def score(windows, first, last):
    v = [per_300s(w["packets"], w["steps"]) for k, w in sorted(windows.items()) if first <= k < last and w["steps"] > 0]
    return sum(v) / len(v) if v else None


def pair(out, s, r, city, first, last):
    """(shared, alone, early_equal) for seed s, city r; None when a run is missing."""
    states = (os.path.join(out, "shared", "seed_%d" % s, "rank_%d" % r), os.path.join(out, "alone", "seed_%d" % s, city))
    runs = []
    for st in states:
        if not os.path.exists(os.path.join(st, "live.json")):
            return None
        seed = read_json(os.path.join(st, "live.json")).get("seed")
        if seed != s + r:
            fail("%s: live.json seed %s, the study's rule says %d (seed %d, rank %d)" % (st, seed, s + r, s, r))
        runs.append(run_windows(st))
    if any(w is None for w in runs):
        return None
    a, b = (score(w, first, last) for w in runs)
    if a is None or b is None:
        return None
    early = [k for k in (0, 1) if k in runs[0] and k in runs[1]]
    equal = all(runs[0][k]["packets"] == runs[1][k]["packets"] and runs[0][k]["sumo"] == runs[1][k]["sumo"]
                for k in early)
    stopped = any(w.get("cut") == "stopped" for run in runs for k, w in run.items() if k < last)
    return a, b, equal and len(early) == 2, stopped


def collect(out, first):
    study = read_json(os.path.join(out, "study.json"))
    last, cities = study["windows"], study["cities"]
    rows = {}
    for r, city in enumerate(cities):
        rows[city] = []
        for s in range(study["seeds"]):
            p = pair(out, s, r, city, first, last)
            if p:
                rows[city].append({"seed": s, "shared": p[0], "alone": p[1], "windows_0_1_equal": p[2],
                                   "interrupted": p[3]})
    return study, rows


def table(study, rows, first):
    out = ["%s, %d windows per run, scores: live packets per window (per 300 s) of the deployed method over windows "
           "%d <= w < %d; shared = one rank of `uabs live --ranks 3` (theta^0 averaged over the cities after every "
           "window), alone = the city by itself with the rank's seed" % (study["preset"], study["windows"], first,
                                                                         study["windows"]),
           "",
           "| city | seeds | shared | alone | shared - alone | std | shared wins | sign-flip p | windows 0-1 equal "
           "| interrupted |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for city, v in rows.items():
        if not v:
            out.append("| %s | 0 | | | | | | | | |" % LABELS.get(city, city))
            continue
        a, b = mean_std([x["shared"] for x in v]), mean_std([x["alone"] for x in v])
        d = [x["shared"] - x["alone"] for x in v]
        md = mean_std(d)
        out.append("| %s | %d | %.1f +- %.1f | %.1f +- %.1f | %+.1f | %.1f | %d/%d | %.3f | %d/%d | %d |" % (
            LABELS.get(city, city), len(v), a[0], a[1], b[0], b[1], md[0], md[1], sum(1 for x in d if x > 0), len(d),
            sign_flip_p(d), sum(1 for x in v if x["windows_0_1_equal"]), len(v), sum(1 for x in v if x["interrupted"])))
    return "\n".join(out) + "\n"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("out", help="the study folder of tools/multi_city_study.sh")
    p.add_argument("--from-window", type=int, default=10, help="first window scored (10)")
    p.add_argument("--out", dest="table", help="the table file (OUT/multi_city.md)")
    a = p.parse_args(argv)
    if a.from_window < 0:
        p.error("--from-window must be >= 0")
    study, rows = collect(a.out, a.from_window)
    text = table(study, rows, a.from_window)
    path = a.table or os.path.join(a.out, "multi_city.md")
    with open(path, "w") as f:
        f.write(text)
    record = {"tool": "tools/multi_city_table.py", "study": os.path.abspath(a.out), "from_window": a.from_window,
              "windows": study["windows"], "rows": rows}
    with open(os.path.splitext(path)[0] + ".json", "w") as f:
        f.write(json.dumps(record, indent=2) + "\n")
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
