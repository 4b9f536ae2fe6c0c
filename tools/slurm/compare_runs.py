#!/usr/bin/python3
"""Compares two run folders of the same configuration number for number.

    compare_runs.py RUN_A RUN_B

summary.json must be equal except for the wall and CPU times ("wall_seconds_per_pair",
"cpu_seconds_per_pair", ...), and every pair's tasks.jsonl and episodes.jsonl equal line by
line except for the keys "seconds" (wall time of a task or a meta-update). Exit status 0 when equal, 1 with the first
differences on stderr.
"""
import json
import sys
from pathlib import Path

RUN_SPECIFIC = {"wall_seconds_per_pair", "seconds", "cpu_seconds", "cpu_seconds_per_pair", "heldout_cpu_seconds",
                "heldout_cpu_seconds_per_pair"}


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in RUN_SPECIFIC}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def lines(path):
    return [strip(json.loads(line)) for line in path.read_text().splitlines() if line]


def main(a, b):
    a, b = Path(a), Path(b)
    problems = []
    sa = strip(json.loads((a / "summary.json").read_text()))
    sb = strip(json.loads((b / "summary.json").read_text()))
    if sa != sb:
        problems.append(f"summary.json differs:\n  {a}: {json.dumps(sa)[:2000]}\n  {b}: {json.dumps(sb)[:2000]}")
    config = json.loads((a / "config.json").read_text())
    pairs = 0
    for method in config["experiment"]["methods"]:
        for seed in config["experiment"]["seeds"]:
            for name in ("tasks.jsonl", "episodes.jsonl"):
                fa, fb = a / method / f"seed_{seed}" / name, b / method / f"seed_{seed}" / name
                if not fa.exists() or not fb.exists():
                    problems.append(f"{method} seed {seed}: {name} missing in {fa if not fa.exists() else fb}")
                elif lines(fa) != lines(fb):
                    problems.append(f"{method} seed {seed}: {name} differs")
            pairs += 1
    if problems:
        print("\n".join(problems[:10]), file=sys.stderr)
        return 1
    print(f"equal: summary.json and {pairs} pairs' tasks.jsonl / episodes.jsonl (wall times aside)")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2]))
