#!/usr/bin/env python3
"""Whether two `uabs live` runs flew the same windows: a re-flown run against a kept one.

    python3 tools/live_compare.py NEW KEPT [--windows N]

NEW and KEPT are state folders or archive folders (docs/results/*/runs/.../seed_<s>/).
Compared over the first N windows both have (default: all of the shorter): every
live/windows.jsonl line without what depends on the wall clock (lag, wall_s,
step_latency_ms, late_steps, waited_s), and in live/tasks.jsonl every method's packets on
the replayed window. Prints "equal" or the first difference (window, file, key) and exits
1 on a difference, 2 when a folder has no such logs.
"""
import argparse
import json
import os
import sys

CLOCK = {"lag", "wall_s", "step_latency_ms", "late_steps", "waited_s"}


def lines(folder, name):
    path = os.path.join(folder, "live", name)
    try:
        with open(path) as f:
            return [json.loads(l) for l in f if l.strip()]
    except (OSError, ValueError) as e:
        sys.stderr.write("live_compare: %s: %s\n" % (path, e))
        sys.exit(2)


def windows(folder):
    return [{k: v for k, v in w.items() if k not in CLOCK} for w in lines(folder, "windows.jsonl")]


def packets(folder):
    return [{"window": t.get("window"), "methods": {m: v.get("packets") for m, v in t.get("methods", {}).items()}}
            for t in lines(folder, "tasks.jsonl")]


def first_difference(a, b, n, name):
    for i, (x, y) in enumerate(zip(a[:n], b[:n])):
        if x != y:
            keys = sorted(k for k in set(x) | set(y) if x.get(k) != y.get(k))
            return "%s line %d (window %s): %s differ" % (name, i, x.get("window"), ", ".join(keys))
    return None


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("new")
    p.add_argument("kept")
    p.add_argument("--windows", type=int)
    a = p.parse_args(argv)
    wa, wb = windows(a.new), windows(a.kept)
    n = min(len(wa), len(wb)) if a.windows is None else a.windows
    if n < 1 or len(wa) < n or len(wb) < n:
        sys.stderr.write("live_compare: %d and %d windows, %d asked\n" % (len(wa), len(wb), n))
        return 2
    diff = first_difference(wa, wb, n, "windows.jsonl") or first_difference(packets(a.new), packets(a.kept), n,
                                                                            "tasks.jsonl")
    print(diff or "equal: %d windows" % n)
    return 1 if diff else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
