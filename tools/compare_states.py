#!/usr/bin/env python3
"""Compares two `uabs live` or `uabs serve` state folders, ignoring only wall times.

    python3 tools/compare_states.py STATE_A STATE_B [--only PATH ...] [--same PREFIX_A PREFIX_B ...]

Every file both folders should hold, by its path under the folder:
- JSON Lines (*.jsonl: live/windows.jsonl, live/tasks.jsonl, live/episodes.jsonl,
  live/run.jsonl, journal.jsonl, logs/*.jsonl, ...): line by line, key by key, in order;
- JSON (*.json: checkpoint.json, live.json, methods.json, a window's facts, ...): the same;
- anything else (checkpoints/, store/, window traces, ...): byte for byte.
Left out: SUMO's logs (*.log) and the lock.

What differs between two runs of the same work, and only that, is not compared:
- wall times, latencies and clocks: the keys in WALL_KEYS, at any depth;
- facts of the process: the keys in PROCESS_KEYS (process ids, TraCI ports), the state
  folder's own path inside strings (compared as "<state>"), and the process id in SUMO's
  log names (`sumo-<pid>-<n>-errors.log`, in run.jsonl's SUMO arguments).
`--same PREFIX_A PREFIX_B` reads PREFIX_A in A's strings as PREFIX_B: two builds run
from two source folders name their own scenario files (live.json's preset scenario,
run.jsonl's sumocfg and SUMO arguments), e.g. `--same /work/ref /work/wt-live`. `--only` compares only these paths.
Key order is compared (the logs are written in a fixed order). Exit status 0 when equal;
1 with the first difference printed; 2 on a usage error.
"""
import argparse
import json
import os
import re
import sys

WALL_KEYS = {
    "time",             # ISO 8601 wall clock of a line
    "wall_s",           # wall seconds of a window / a run
    "wall_seconds",     # the service's
    "loop_s",           # the live loop's wall seconds
    "learner_s",        # the learner's wall seconds on a window
    "waited_s",         # a window's wait in the learner's queue
    "seconds",          # adaptation and meta-update wall seconds
    "step_latency_ms",  # wall time per live step
    "late_steps",       # pacing: steps behind their wall-clock due time
    "max_late_s",
}
PROCESS_KEYS = {"pid", "server_pid", "port"}
SKIPPED_NAMES = {"lock"}
SUMO_LOG_PID = re.compile(r"sumo-\d+-")


def files_of(root):
    out = set()
    for folder, _, names in os.walk(root):
        for n in names:
            if n in SKIPPED_NAMES or n.endswith(".log"):
                continue
            out.add(os.path.relpath(os.path.join(folder, n), root))
    return out


SAME = []  # (prefix of A, prefix of B)


def normalise(value, states, side):
    if isinstance(value, str):
        for state in states:  # either folder's path (a copied folder holds the other's)
            value = value.replace(state, "<state>")
        if side == 0:
            for pa, pb in SAME:
                value = value.replace(pa, pb)
        return SUMO_LOG_PID.sub("sumo-<pid>-", value)
    return value


def first_difference(a, b, state_a, state_b, where):
    """The first place where two JSON values differ (None when they agree)."""
    if isinstance(a, dict) and isinstance(b, dict):
        ka = [k for k in a if k not in WALL_KEYS and k not in PROCESS_KEYS]
        kb = [k for k in b if k not in WALL_KEYS and k not in PROCESS_KEYS]
        if ka != kb:
            return "%s: keys %s != %s" % (where, ka, kb)
        for k in ka:
            d = first_difference(a[k], b[k], state_a, state_b, where + "." + k)
            if d:
                return d
        return None
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return "%s: %d != %d elements" % (where, len(a), len(b))
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, state_a, state_b, "%s[%d]" % (where, i))
            if d:
                return d
        return None
    x, y = normalise(a, (state_a, state_b), 0), normalise(b, (state_a, state_b), 1)
    # 1 and 1.0 are the same number in JSON but not the same text: compare types too.
    if x != y or type(x) is not type(y):
        return "%s: %s != %s" % (where, json.dumps(a), json.dumps(b))
    return None


def compare_file(rel, a_root, b_root):
    pa, pb = os.path.join(a_root, rel), os.path.join(b_root, rel)
    if rel.endswith(".jsonl"):
        with open(pa) as fa, open(pb) as fb:
            la = [l for l in fa.read().split("\n") if l.strip()]
            lb = [l for l in fb.read().split("\n") if l.strip()]
        for n, (x, y) in enumerate(zip(la, lb), 1):
            d = first_difference(json.loads(x), json.loads(y), a_root, b_root, "line %d" % n)
            if d:
                return d
        if len(la) != len(lb):
            return "%d != %d lines" % (len(la), len(lb))
        return None
    if rel.endswith(".json"):
        with open(pa) as fa, open(pb) as fb:
            return first_difference(json.load(fa), json.load(fb), a_root, b_root, "$")
    with open(pa, "rb") as fa, open(pb, "rb") as fb:
        x, y = fa.read(), fb.read()
    if x != y:
        at = next((i for i, (p, q) in enumerate(zip(x, y)) if p != q), min(len(x), len(y)))
        return "bytes differ at offset %d (%d and %d bytes)" % (at, len(x), len(y))
    return None


def main(argv):
    p = argparse.ArgumentParser(description="Compares two live or serve state folders, ignoring only wall times.")
    p.add_argument("state_a")
    p.add_argument("state_b")
    p.add_argument("--only", nargs="+", default=[], metavar="PATH", help="compare only these paths")
    p.add_argument("--same", nargs=2, action="append", default=[], metavar=("PREFIX_A", "PREFIX_B"),
                   help="compare PREFIX_A in A's strings as PREFIX_B in B's")
    args = p.parse_args(argv)
    SAME[:] = [tuple(os.path.abspath(x) for x in pair) for pair in args.same]
    a_root, b_root = os.path.abspath(args.state_a), os.path.abspath(args.state_b)
    for root in (a_root, b_root):
        if not os.path.isdir(root):
            print("%s: not a folder" % root, file=sys.stderr)
            return 2
    fa, fb = files_of(a_root), files_of(b_root)
    only = [os.path.normpath(x) for x in args.only]
    wanted = sorted(set(only)) if only else sorted(fa | fb)
    for rel in wanted:
        if rel not in fa or rel not in fb:
            print("%s: only in %s" % (rel, a_root if rel in fa else b_root if rel in fb else "neither"))
            return 1
        d = compare_file(rel, a_root, b_root)
        if d:
            print("%s: %s" % (rel, d))
            return 1
    print("equal: %d files (wall times, process ids and ports not compared)" % len(wanted))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
