#!/usr/bin/env python3
"""ctest LiveTools.LiveCompare: tools/live_compare.py on synthetic run folders (no SUMO).

Two runs of 3 windows that differ only in wall-clock keys are equal; a shadow method's
packets changed on window 1 are named (tasks.jsonl, window 1, exit 1); a window's end
position changed is named (windows.jsonl, end_position); --windows 1 compares window 0
only (equal); a folder without logs exits 2.
"""
import copy
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "tools", "live_compare.py")


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def write(folder, windows, tasks):
    os.makedirs(os.path.join(folder, "live"), exist_ok=True)
    for name, rows in (("windows.jsonl", windows), ("tasks.jsonl", tasks)):
        with open(os.path.join(folder, "live", name), "w") as f:
            f.writelines(json.dumps(r) + "\n" for r in rows)


def compare(a, b, *extra):
    r = subprocess.run([sys.executable, TOOL, a, b, *extra], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def main():
    windows = [{"window": w, "packets": 100.0 + w, "end_position": [w, 0], "wall_s": 1.0, "lag": {"queued": 0}}
               for w in range(3)]
    tasks = [{"window": w, "methods": {"comps": {"packets": 100.0 + w}, "hover": {"packets": 90.0}}, "learner_s": 2.0}
             for w in range(3)]
    with tempfile.TemporaryDirectory() as tmp:
        kept = os.path.join(tmp, "kept")
        write(kept, windows, tasks)
        clock = copy.deepcopy(windows)
        for w in clock:
            w["wall_s"], w["lag"] = 9.0, {"queued": 3}
        write(os.path.join(tmp, "clock"), clock, tasks)
        rc, out = compare(os.path.join(tmp, "clock"), kept)
        if rc != 0 or "equal: 3 windows" not in out:
            fail("wall-clock keys made a difference: %d %s" % (rc, out))
        shadow = copy.deepcopy(tasks)
        shadow[1]["methods"]["hover"]["packets"] = 91.0
        write(os.path.join(tmp, "shadow"), windows, shadow)
        rc, out = compare(os.path.join(tmp, "shadow"), kept)
        if rc != 1 or "tasks.jsonl line 1 (window 1): methods differ" not in out:
            fail("a shadow's packets: %d %s" % (rc, out))
        moved = copy.deepcopy(windows)
        moved[2]["end_position"] = [2, 1]
        write(os.path.join(tmp, "moved"), moved, tasks)
        rc, out = compare(os.path.join(tmp, "moved"), kept)
        if rc != 1 or "windows.jsonl line 2 (window 2): end_position differ" not in out:
            fail("an end position: %d %s" % (rc, out))
        rc, out = compare(os.path.join(tmp, "moved"), kept, "--windows", "1")
        if rc != 0 or "equal: 1 windows" not in out:
            fail("--windows 1: %d %s" % (rc, out))
        rc, out = compare(os.path.join(tmp, "none"), kept)
        if rc != 2 or "windows.jsonl" not in out:
            fail("a folder without logs: %d %s" % (rc, out))
    print("PASS: live_compare")
    return 0


if __name__ == "__main__":
    sys.exit(main())
