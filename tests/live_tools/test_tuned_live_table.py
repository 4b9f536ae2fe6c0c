#!/usr/bin/env python3
"""ctest LiveTools.TunedLiveTable: tools/tuned_live_table.py on a synthetic archive (no SUMO,
no uabs) with values computed by hand.

3 seeds, 12 windows of 300 s, scored from window 10. comps-ppo flies 100 + s packets per
window, transfer-ppo 98 + 2 s, the references' run hover 90 and greedy 120 on every seed:
- comps-ppo - transfer-ppo: +2, +1, 0 -> mean +1.0, wins 2/3, sign-flip p = 4/8 = 0.500;
- fractions of greedy: comps-ppo 101 / 120 = 0.842, transfer-ppo 100 / 120 = 0.833;
- comps-ppo - hover: +10, +11, +12 -> mean +11.0, 3/3, p = 2/8 = 0.250;
- the best CoMPS and transfer are the winners of the committed urban study
  (docs/results/tune/urban), whichever they are: learners not run are "not run yet";
- a run of seed 1 that flew other windows (another SUMO clock) stops the tool naming it;
- --max-users 30: in a second archive window 11 has 40 ground users and comps-ppo flies 200
  there: without the option comps-ppo is (100 + s + 200) / 2 = 150.5 +- 0.5, with it window
  11 is left out and comps-ppo is 101.0 +- 1.0 again.
"""
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "tools", "tuned_live_table.py")


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def write_run(state, seed, deployed, packets, shadows=None, shift=0.0, busy=False, late=None):
    """Windows 0-11; busy: window 11 has 40 ground users; late: the deployed flies that in window 11."""
    os.makedirs(os.path.join(state, "live"))
    json.dump({"seed": seed}, open(os.path.join(state, "live.json"), "w"))
    methods = [deployed] + list(shadows or {})
    json.dump([{"name": m, "label": m, "colour": "C0", "learns": False} for m in methods],
              open(os.path.join(state, "live", "methods.json"), "w"))
    with open(os.path.join(state, "live", "windows.jsonl"), "w") as w_out, \
            open(os.path.join(state, "live", "tasks.jsonl"), "w") as t_out:
        for w in range(12):
            p = packets if w >= 10 else 1.0
            p = late if late is not None and w == 11 else p
            users = 40.0 if busy and w == 11 else 20.0
            w_out.write(json.dumps({"window": w, "steps": 300, "sim_begin_s": 600.0 + 300 * w + shift, "packets": p,
                                    "ground_users": {"mean": users}, "cut": "length"}) + "\n")
            m = {deployed: {"packets": p}}
            for name, value in (shadows or {}).items():
                m[name] = {"packets": value if w >= 10 else 1.0}
            t_out.write(json.dumps({"window": w, "steps": 300, "deployed": deployed, "methods": m,
                                    "learner_s": 1.5}) + "\n")


def table(archive, *extra):
    p = subprocess.run([sys.executable, TOOL, archive, *extra], capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def row(text, label):
    for line in text.splitlines():
        if line.startswith("| " + label + " |"):
            return [c.strip() for c in line.strip("|").split("|")]
    fail("no row %r in:\n%s" % (label, text))


def main():
    with tempfile.TemporaryDirectory() as tmp:
        for s in range(3):
            write_run(os.path.join(tmp, "comps-ppo", "seed_%d" % s), s, "comps", 100.0 + s)
            write_run(os.path.join(tmp, "transfer-ppo", "seed_%d" % s), s, "transfer", 98.0 + 2 * s)
            write_run(os.path.join(tmp, "references", "seed_%d" % s), s, "hover", 90.0,
                      {"greedy": 120.0, "random": 80.0, "centroid": 95.0})
        code, out = table(tmp)
        if code != 0:
            fail("the tool failed:\n" + out)
        if row(out, "comps-ppo")[1:4] != ["3", "101.0 +- 1.0", "0.842"]:
            fail("comps-ppo row: %s" % row(out, "comps-ppo"))
        if row(out, "transfer-ppo")[1:4] != ["3", "100.0 +- 2.0", "0.833"]:
            fail("transfer-ppo row: %s" % row(out, "transfer-ppo"))
        if row(out, "comps-ppo - transfer-ppo")[1:] != ["3", "+1.0", "1.0", "2/3", "0.500"]:
            fail("comps-ppo - transfer-ppo: %s" % row(out, "comps-ppo - transfer-ppo"))
        if row(out, "comps-ppo - hover")[1:] != ["3", "+11.0", "1.0", "3/3", "0.250"]:
            fail("comps-ppo - hover: %s" % row(out, "comps-ppo - hover"))
        if "not run yet" not in row(out, "conventional-ppo")[2]:
            fail("conventional-ppo: %s" % row(out, "conventional-ppo"))
        os.rename(os.path.join(tmp, "transfer-ppo", "seed_1"), os.path.join(tmp, "moved"))
        write_run(os.path.join(tmp, "transfer-ppo", "seed_1"), 1, "transfer", 100.0, shift=1.0)
        code, out = table(tmp)
        if code == 0 or "seed 1" not in out or "transfer-ppo" not in out:
            fail("other windows of one seed were not refused:\n" + out)
    with tempfile.TemporaryDirectory() as tmp:
        for s in range(3):
            write_run(os.path.join(tmp, "comps-ppo", "seed_%d" % s), s, "comps", 100.0 + s, busy=True, late=200.0)
            write_run(os.path.join(tmp, "references", "seed_%d" % s), s, "hover", 90.0,
                      {"greedy": 120.0, "random": 80.0, "centroid": 95.0}, busy=True)
        code, out = table(tmp)
        if code != 0 or row(out, "comps-ppo")[1:3] != ["3", "150.5 +- 0.5"]:
            fail("comps-ppo over every window: %s" % out)
        code, out = table(tmp, "--max-users", "30")
        if code != 0 or row(out, "comps-ppo")[1:3] != ["3", "101.0 +- 1.0"]:
            fail("comps-ppo with --max-users 30: %s" % out)
        if "with at most 30 ground users" not in out:
            fail("the header does not name --max-users:\n" + out)
    print("PASS: tuned_live_table on a synthetic archive")
    return 0


if __name__ == "__main__":
    sys.exit(main())
