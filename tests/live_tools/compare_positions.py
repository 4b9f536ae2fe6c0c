#!/usr/bin/env python3
"""Compare two position recordings of tests/live_tools/traci_client.py.

    python3 tests/live_tools/compare_positions.py A.jsonl B.jsonl

Exit 0 iff both files have the same steps (same count, same times) with the same vehicles
at exactly equal positions; otherwise print the first difference and exit 1 (2 when a file
cannot be read).
"""
import json
import sys


def load(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def first_difference(a, b):
    for i, (sa, sb) in enumerate(zip(a, b)):
        if sa["t"] != sb["t"]:
            return "step %d: time %r vs %r" % (i, sa["t"], sb["t"])
        va, vb = sa["vehicles"], sb["vehicles"]
        for v in sorted(set(va) | set(vb)):
            if v not in vb:
                return "step %d (t=%r): vehicle %s only in the first file" % (i, sa["t"], v)
            if v not in va:
                return "step %d (t=%r): vehicle %s only in the second file" % (i, sa["t"], v)
            if va[v] != vb[v]:
                return "step %d (t=%r): vehicle %s at %r vs %r" % (i, sa["t"], v, va[v], vb[v])
    if len(a) != len(b):
        return "%d steps vs %d steps" % (len(a), len(b))
    return None


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        a, b = load(sys.argv[1]), load(sys.argv[2])
    except (OSError, ValueError, KeyError) as e:
        print("compare_positions: cannot read: %s" % e, file=sys.stderr)
        return 2
    diff = first_difference(a, b)
    if diff:
        print("compare_positions: %s and %s differ: %s" % (sys.argv[1], sys.argv[2], diff))
        return 1
    n = sum(len(s["vehicles"]) for s in a)
    print("compare_positions: equal (%d steps, %d vehicle positions)" % (len(a), n))
    return 0


if __name__ == "__main__":
    sys.exit(main())
