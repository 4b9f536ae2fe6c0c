#!/usr/bin/env python3
"""tools/tune/plot_trials.py on a synthetic trials.jsonl (the shape tools/tune.py --collect
writes) against hand-made values:

  transfer-ppo trials 0-2 with eta 1e-3, 1e-2, 1e-1 and scores 50, 80, 20 (winner: trial 1);
  comps-reinforce trials 0-1 with scores 10 and 30 (winner: trial 1), one of them Adam with
  normalised returns; a trial whose score is NaN is not drawn. Every scored trial is one
  point with its eta, score, optimizer and returns; a line without reinforce.learning_rate
  is refused naming the file and the line.

    test_plot_trials.py
"""
import json
import math
import os
import shutil
import subprocess
import tempfile
import unittest

from live_util import plot_python, write_json

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOL = os.path.join(ROOT, "tools", "tune", "plot_trials.py")


def trial(learner, n, eta, score, opt="sgd", returns="raw"):
    return {"learner": learner, "trial": n, "score": score, "seeds": [100, 101, 102],
            "keys": {"reinforce.learning_rate": eta, "reinforce.optimizer.kind": opt, "reinforce.returns": returns}}


class PlotTrials(unittest.TestCase):
    def setUp(self):
        self.py = plot_python()
        if self.py is None:
            self.skipTest("no python3 with matplotlib")
        self.dir = tempfile.mkdtemp(prefix="uabs-plot-trials-")

    def tearDown(self):
        if hasattr(self, "dir"):
            shutil.rmtree(self.dir, ignore_errors=True)

    def run_tool(self, rows):
        study = os.path.join(self.dir, "study")
        write_json(os.path.join(study, "trials.jsonl"), rows, lines=True)
        png, dump = os.path.join(self.dir, "t.png"), os.path.join(self.dir, "t.json")
        r = subprocess.run([self.py, TOOL, study, "--out", png, "--dump", dump], capture_output=True, text=True)
        return r, (json.load(open(dump)) if r.returncode == 0 else None), study

    def test_every_scored_trial_is_a_point_and_the_best_is_the_winner(self):
        rows = [trial("transfer-ppo", 0, 1e-3, 50.0), trial("transfer-ppo", 1, 1e-2, 80.0, "adam"),
                trial("transfer-ppo", 2, 1e-1, 20.0), trial("comps-reinforce", 0, 1e-3, 10.0),
                trial("comps-reinforce", 1, 2e-3, 30.0, "adam", "normalized"),
                trial("comps-reinforce", 2, 3e-3, math.nan)]
        r, dump, _ = self.run_tool(rows)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(dump["winners"], {"transfer-ppo": 1, "comps-reinforce": 1})
        self.assertEqual(sorted(map(tuple, dump["transfer-ppo"])),
                         [(1e-3, 50.0, "sgd", "raw", 0), (1e-2, 80.0, "adam", "raw", 1), (1e-1, 20.0, "sgd", "raw", 2)])
        self.assertEqual(sorted(map(tuple, dump["comps-reinforce"])),
                         [(1e-3, 10.0, "sgd", "raw", 0), (2e-3, 30.0, "adam", "normalized", 1)])

    def test_a_trial_without_its_eta_is_refused_by_file_and_line(self):
        bad = trial("transfer-ppo", 1, 1e-2, 80.0)
        del bad["keys"]["reinforce.learning_rate"]
        r, _, study = self.run_tool([trial("transfer-ppo", 0, 1e-3, 50.0), bad])
        self.assertNotEqual(r.returncode, 0)
        self.assertIn(os.path.join(study, "trials.jsonl"), r.stderr)
        self.assertIn("line 2", r.stderr)


if __name__ == "__main__":
    unittest.main()
