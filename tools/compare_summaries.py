#!/usr/bin/env python3
"""Compares two run folders' results number for number, ignoring only wall and CPU times.

    python3 tools/compare_summaries.py RUN_A RUN_B

Compares summary.json (every key but the times per pair), summary.md (every column
but the last two, the wall and CPU seconds per pair; a summary from before the CPU
column has only the wall one) and, for every (method, seed) pair, the packets,
returns, coverage and best episode of every task in tasks.jsonl. Exit 0 when equal.
"""
import json
import os
import sys


TIMES = {"wall_seconds_per_pair", "seconds", "cpu_seconds", "cpu_seconds_per_pair", "heldout_cpu_seconds",
         "heldout_cpu_seconds_per_pair"}


def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in TIMES}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x


def md_rows(path):
    """summary.md's lines, the per-method table without its time columns (wall, CPU s/pair)."""
    rows, times = [], 0
    with open(path) as f:
        for line in f:
            if line.strip().endswith("wall s/pair |"):
                times = 1
            elif line.strip().endswith("wall s/pair | CPU s/pair |"):
                times = 2
            elif not line.strip():
                times = 0
            rows.append("|".join(line.split("|")[:-1 - times]) if times else line)
    return rows


def task_lines(run):
    out = {}
    for method in sorted(os.listdir(run)):
        folder = os.path.join(run, method)
        if not os.path.isdir(folder):
            continue
        for seed in sorted(os.listdir(folder)):
            path = os.path.join(folder, seed, "tasks.jsonl")
            if os.path.exists(path):
                with open(path) as f:
                    out[(method, seed)] = [
                        {k: j[k] for k in ("task", "packets", "returns", "coverage", "best_episode", "mean_packets")}
                        for j in map(json.loads, f)]
    return out


def main(a, b):
    problems = []
    sa, sb = (json.load(open(os.path.join(r, "summary.json"))) for r in (a, b))
    if strip(sa) != strip(sb):
        problems.append("summary.json differs (beyond wall times)")
    if md_rows(os.path.join(a, "summary.md")) != md_rows(os.path.join(b, "summary.md")):
        problems.append("summary.md differs (beyond wall times)")
    ta, tb = task_lines(a), task_lines(b)
    if ta.keys() != tb.keys():
        problems.append("different pairs: %s vs %s" % (sorted(ta), sorted(tb)))
    for k in sorted(set(ta) & set(tb)):
        if ta[k] != tb[k]:
            problems.append("%s/%s: tasks.jsonl results differ" % k)
    for p in problems:
        print(p)
    if not problems:
        print("equal: summary.json, summary.md and %d pairs' per-task results (wall times aside)" % len(ta))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
