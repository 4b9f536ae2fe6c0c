#!/usr/bin/env python3
"""ctest LiveTools.MultiCityTable: tools/multi_city_table.py on a synthetic study folder
(no SUMO, no uabs) with values computed by hand.

Study: 4 seeds, W = 12 windows, scored from window 10 (windows 10 and 11).
- Bologna (rank 0): shared 100 + s per window, alone 98 + s: differences +2 on every seed,
  4/4 wins, sign-flip p = 2/16 = 0.125; window 11 of seed 0's shared run was cut early
  (150 steps, 50.5 packets: 101 per 300 s, the same score);
- default (rank 1): differences +1, -1, +3, -3: mean 0, p = 1; windows 0-1 differ on seed 3;
  seed 1's alone run has a window cut `stopped` (an interruption): 1 interrupted seed;
- osm (rank 2): seed 2's alone run is missing: 3 seeds; a window >= W (12) is ignored.
A live.json whose seed is not s + r stops the tool with an error naming the folder.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "tools", "multi_city_table.py")
CITIES = ["bologna", "default", "osm"]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def write_run(state, seed, packets, early=(7.0, 8.0), cut=None, extra=None, stopped=None):
    os.makedirs(os.path.join(state, "live"))
    json.dump({"seed": seed}, open(os.path.join(state, "live.json"), "w"))
    with open(os.path.join(state, "live", "windows.jsonl"), "w") as f:
        for w in range(12):
            p, steps = (early[w] if w < 2 else (packets if w >= 10 else 1.0)), 300
            if cut is not None and w == cut:
                p, steps = packets / 2, 150
            line = {"window": w, "steps": steps, "packets": p, "sumo": {"seed": 1000 + seed}}
            if w == stopped:
                line["cut"] = "stopped"
            f.write(json.dumps(line) + "\n")
        if extra is not None:
            f.write(json.dumps({"window": 12, "steps": 300, "packets": extra, "sumo": {"seed": 1000 + seed}}) + "\n")


def build(top):
    json.dump({"windows": 12, "seeds": 4, "cities": CITIES, "preset": "urban"}, open(os.path.join(top, "study.json"), "w"))
    diffs_default = [1, -1, 3, -3]
    for s in range(4):
        sh = lambda r: os.path.join(top, "shared", "seed_%d" % s, "rank_%d" % r)  # noqa: E731
        al = lambda c: os.path.join(top, "alone", "seed_%d" % s, c)  # noqa: E731
        write_run(sh(0), s, 100.0 + s, cut=11 if s == 0 else None)
        write_run(al("bologna"), s, 98.0 + s)
        write_run(sh(1), s + 1, 50.0 + diffs_default[s])
        write_run(al("default"), s + 1, 50.0, early=(7.0, 9.0) if s == 3 else (7.0, 8.0), stopped=5 if s == 1 else None)
        write_run(sh(2), s + 2, 20.0, extra=1e6)
        if s != 2:
            write_run(al("osm"), s + 2, 10.0)


def main():
    top = tempfile.mkdtemp(prefix="uabs-mct-")
    try:
        build(top)
        p = subprocess.run([sys.executable, TOOL, top], capture_output=True, text=True)
        if p.returncode != 0:
            fail("exit %d: %s" % (p.returncode, p.stderr))
        print(p.stdout)
        rows = json.load(open(os.path.join(top, "multi_city.json")))["rows"]
        b, d, o = rows["bologna"], rows["default"], rows["osm"]
        if [x["shared"] for x in b] != [100.0, 101.0, 102.0, 103.0] or [x["alone"] for x in b] != [98.0, 99.0, 100.0, 101.0]:
            fail("Bologna scores %s" % b)
        if [round(x["shared"] - x["alone"], 9) for x in d] != [1, -1, 3, -3]:
            fail("default differences %s" % d)
        if [x["seed"] for x in o] != [0, 1, 3] or any(x["shared"] != 20.0 for x in o):
            fail("osm rows %s (seed 2 missing, window 12 ignored)" % o)
        if [x["windows_0_1_equal"] for x in d] != [True, True, True, False]:
            fail("windows 0-1 equality %s" % d)
        lines = {l.split("|")[1].strip(): [c.strip() for c in l.split("|")[1:-1]] for l in p.stdout.splitlines()
                 if l.startswith("| ") and not l.startswith("| city |")}
        if lines["Bologna joined"][6:9] != ["4/4", "0.125", "4/4"] or lines["Bologna joined"][4] != "+2.0":
            fail("Bologna line %s" % lines["Bologna joined"])
        if lines["bundled default"][4] != "+0.0" or lines["bundled default"][7] != "1.000" \
                or lines["bundled default"][9] != "1" or lines["Bologna joined"][9] != "0":
            fail("default line %s" % lines["bundled default"])
        if lines["OSM city"][1] != "3" or lines["OSM city"][7] != "0.250":
            fail("osm line %s" % lines["OSM city"])
        json.dump({"seed": 5}, open(os.path.join(top, "alone", "seed_1", "osm", "live.json"), "w"))
        p = subprocess.run([sys.executable, TOOL, top], capture_output=True, text=True)
        if p.returncode != 1 or "seed_1/osm" not in p.stderr or "Traceback" in p.stderr:
            fail("a wrong seed: exit %d, %r" % (p.returncode, p.stderr))
    finally:
        shutil.rmtree(top)
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
