#!/usr/bin/env python3
"""tools/plot_heldout.py on small synthetic run folders (config.json, methods.json and
<method>/seed_<s>/{heldout.jsonl, done.json}, the shapes of a `uabs experiment` run) against
hand-computed lines:

  one row joining two runs, comps on PPO and transfer on REINFORCE (issue 19's tuned runs),
  heldout.after = [0, 3], n in {0, 2}, 2 held-out tasks, seeds 0-2 (seed 2 of transfer has
  no done.json: it must not count);
  comps, PPO: packets = 10 * seed + 5 * n + task (+ 100 after task 3), so the mean over the
  two held-out tasks is 10 * seed + 5 * n + 0.5 and the mean over seeds 0-2 is 10.5 + 5 n;
  10th percentile of {0.5, 10.5, 20.5} + 5 n: 0.5 + 0.2 * 10 = 2.5 + 5 n; 90th 18.5 + 5 n;
  transfer, REINFORCE: packets = 7 on seed 0 and 9 on seed 1 everywhere: mean 8.
  The lines name their task phase, PPO and REINFORCE get different line styles, the hover
  reference (learns: false) draws no line; runs whose heldout.after differ are refused by
  name, and a row without a run folder too.

    test_plot_heldout.py
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from live_util import plot_python, write_json

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOL = os.path.join(ROOT, "tools", "plot_heldout.py")


def make_run(folder, method, label, colour, phase, packets, seeds_done, after=(0, 3)):
    write_json(os.path.join(folder, "config.json"), {
        "experiment": {"seeds": [0, 1, 2]}, "reinforce": {"task_phase": phase},
        "heldout": {"tasks": 2, "after": list(after), "episodes": [0, 2]}})
    write_json(os.path.join(folder, "methods.json"), [
        {"name": method, "label": label, "colour": colour, "learns": True},
        {"name": "hover", "label": "hover", "colour": "tab:gray", "learns": False}])
    for s in (0, 1, 2):
        pair = os.path.join(folder, method, "seed_%d" % s)
        write_json(os.path.join(pair, "heldout.jsonl"), [
            {"method": method, "seed": s, "after_task": a, "heldout_task": h, "episodes_n": n,
             "packets": packets(s, a, n, h)} for a in after for n in (0, 2) for h in (0, 1)], lines=True)
        if s in seeds_done:
            write_json(os.path.join(pair, "done.json"), {})
        write_json(os.path.join(folder, "hover", "seed_%d" % s, "heldout.jsonl"), [], lines=True)


class PlotHeldout(unittest.TestCase):
    def setUp(self):
        self.py = plot_python()
        if self.py is None:
            self.skipTest("no python3 with matplotlib")
        self.dir = tempfile.mkdtemp(prefix="uabs-plot-heldout-")
        self.comps = os.path.join(self.dir, "comps-ppo")
        self.transfer = os.path.join(self.dir, "transfer-reinforce")
        make_run(self.comps, "comps", "CoMPS", "tab:red", "ppo",
                 lambda s, a, n, h: 10.0 * s + 5.0 * n + h + (100.0 if a == 3 else 0.0), {0, 1, 2})
        make_run(self.transfer, "transfer", "transfer RL", "tab:blue", "reinforce",
                 lambda s, a, n, h: 7.0 if s == 0 else 9.0, {0, 1})

    def tearDown(self):
        if hasattr(self, "dir"):
            shutil.rmtree(self.dir, ignore_errors=True)

    def run_tool(self, *rows):
        png, dump = os.path.join(self.dir, "h.png"), os.path.join(self.dir, "h.json")
        r = subprocess.run([self.py, TOOL, *rows, "--out", png, "--dump", dump], capture_output=True, text=True)
        return r, (json.load(open(dump)) if r.returncode == 0 else None), png

    def test_one_row_of_two_runs_gives_the_hand_computed_lines(self):
        r, dump, png = self.run_tool("tuned=%s,%s" % (self.comps, self.transfer))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertGreater(os.path.getsize(png), 0)
        lines = dump["tuned"]
        self.assertEqual(sorted(lines), ["CoMPS, PPO", "transfer RL, REINFORCE"])
        for i, extra in (("0", 0.0), ("3", 100.0)):
            ns, means, low, high, _ = lines["CoMPS, PPO"][i]
            self.assertEqual(ns, [0, 2])
            for k, n in enumerate(ns):
                self.assertAlmostEqual(means[k], 10.5 + 5 * n + extra)
                self.assertAlmostEqual(low[k], 2.5 + 5 * n + extra)
                self.assertAlmostEqual(high[k], 18.5 + 5 * n + extra)
            ns, means, low, high, _ = lines["transfer RL, REINFORCE"][i]
            self.assertEqual(means, [8.0, 8.0])  # seed 2 unfinished: 7 and 9 only
            self.assertAlmostEqual(low[0], 7.2)
        self.assertNotEqual(lines["CoMPS, PPO"]["0"][4], lines["transfer RL, REINFORCE"]["0"][4])

    def test_one_run_per_row_names_no_phase(self):
        r, dump, _ = self.run_tool("grid=%s" % self.comps)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(list(dump["grid"]), ["CoMPS"])

    def test_runs_with_different_positions_are_refused_by_name(self):
        other = os.path.join(self.dir, "other")
        make_run(other, "comps", "CoMPS", "tab:red", "ppo", lambda s, a, n, h: 1.0, {0}, after=(0, 4))
        r, _, _ = self.run_tool("tuned=%s,%s" % (self.comps, other))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn(other, r.stderr)
        self.assertIn("heldout.after", r.stderr)

    def test_a_row_without_a_run_folder_is_refused(self):
        r, _, _ = self.run_tool("tuned=")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("LABEL=RUN_DIR", r.stderr)
        r, _, _ = self.run_tool("tuned=%s" % os.path.join(self.dir, "absent"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("config.json", r.stderr)


if __name__ == "__main__":
    unittest.main()
