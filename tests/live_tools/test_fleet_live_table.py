#!/usr/bin/env python3
"""ctest LiveTools.FleetLiveTable: tools/fleet_live_table.py on a synthetic archive (no SUMO,
no uabs) with values computed by hand.

Two seeds, 12 windows of 300 s, scored from window 10. U = 1: CoMPS 100 + s packets per
window, served fraction 0.25 (its coverage); U = 2 (independent): CoMPS 180 + 3 s, served
0.5, 4 separation hovers per window; greedy 110 and 200 on every seed.
- CoMPS per UABS at U = 2: (180 + 181.5) / 2 ... the mean over seeds 181.5, per UABS 90.8;
- CoMPS U = 2 minus U = 1: +80, +82 -> mean +81.0, std 1.4, 2/2, sign-flip p = 2/4 = 0.500;
- greedy U = 2 minus U = 1: +90 on both seeds -> +90.0, std 0.0, 2/2, p = 0.500;
- the flown table: U = 2 served 0.500, separation hovers 4.0 per window;
- U = 2 pooled: CoMPS 170 + s -> against U = 1 +70 on both seeds (+70.0, std 0.0, 2/2, p 0.500),
  independent minus pooled +10, +12 -> +11.0, std 1.4;
- inside U = 2 independent, CoMPS minus greedy: -20, -17 -> -18.5, std 2.1, 0/2, p 0.500.
"""
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "tools", "fleet_live_table.py")


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def write_run(state, seed, comps, greedy, served, hovers=None):
    os.makedirs(os.path.join(state, "live"))
    json.dump({"seed": seed}, open(os.path.join(state, "live.json"), "w"))
    json.dump([{"name": m, "label": m, "colour": "C0", "learns": m == "comps"} for m in ("comps", "greedy")],
              open(os.path.join(state, "live", "methods.json"), "w"))
    with open(os.path.join(state, "live", "windows.jsonl"), "w") as w_out, \
            open(os.path.join(state, "live", "tasks.jsonl"), "w") as t_out:
        for w in range(12):
            c, g = (comps, greedy) if w >= 10 else (1.0, 1.0)
            line = {"window": w, "steps": 300, "packets": c, "ground_users": {"mean": 20.0}, "cut": "length"}
            if hovers is None:
                line["coverage"] = served
            else:
                line.update({"coverage": served, "served": served, "separation_hovers": hovers})
            w_out.write(json.dumps(line) + "\n")
            t_out.write(json.dumps({"window": w, "steps": 300, "deployed": "comps", "learner_s": 1.0,
                                    "methods": {"comps": {"packets": c}, "greedy": {"packets": g}}}) + "\n")


def row(text, label):
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells and cells[0] == label:
            return cells
    fail("no row %r in:\n%s" % (label, text))


def main():
    with tempfile.TemporaryDirectory() as tmp:
        for s in (0, 1):
            write_run(os.path.join(tmp, "1-independent", "seed_%d" % s), s, 100.0 + s, 110.0, 0.25)
            write_run(os.path.join(tmp, "2-independent", "seed_%d" % s), s, 180.0 + 3 * s, 200.0, 0.5, hovers=4)
            write_run(os.path.join(tmp, "2-pooled", "seed_%d" % s), s, 170.0 + s, 195.0, 0.5, hovers=4)
        p = subprocess.run([sys.executable, TOOL, tmp], capture_output=True, text=True)
        if p.returncode != 0:
            fail("the tool failed:\n" + p.stdout + p.stderr)
        out = p.stdout
        if row(out, "CoMPS: U = 2 minus U = 1")[1:] != ["2", "+81.0", "1.4", "2/2", "0.500"]:
            fail("CoMPS U = 2 - U = 1: %s" % row(out, "CoMPS: U = 2 minus U = 1"))
        if row(out, "greedy: U = 2 minus U = 1")[1:] != ["2", "+90.0", "0.0", "2/2", "0.500"]:
            fail("greedy U = 2 - U = 1: %s" % row(out, "greedy: U = 2 minus U = 1"))
        if row(out, "CoMPS: U = 2 pooled minus U = 1")[1:] != ["2", "+70.0", "0.0", "2/2", "0.500"]:
            fail("CoMPS U = 2 pooled - U = 1: %s" % row(out, "CoMPS: U = 2 pooled minus U = 1"))
        if row(out, "CoMPS, U = 2: independent minus pooled")[1:] != ["2", "+11.0", "1.4", "2/2", "0.500"]:
            fail("CoMPS U = 2 independent - pooled: %s" % row(out, "CoMPS, U = 2: independent minus pooled"))
        if row(out, "U = 2 independent: CoMPS minus greedy")[1:] != ["2", "-18.5", "2.1", "0/2", "0.500"]:
            fail("U = 2 CoMPS - greedy: %s" % row(out, "U = 2 independent: CoMPS minus greedy"))
        flown = [l for l in out.splitlines() if l.startswith("| 2 | independent | 2 | 181.5")]
        if len(flown) != 1 or "0.500 +- 0.000" not in flown[0] or "90.8 +- 1.1" not in flown[0] or "4.0 +- 0.0" not in flown[0]:
            fail("the flown U = 2 row: %s\n%s" % (flown, out))
    print("PASS: fleet_live_table on a synthetic archive")
    return 0


if __name__ == "__main__":
    sys.exit(main())
