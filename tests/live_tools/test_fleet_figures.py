#!/usr/bin/env python3
"""tools/plot_results.py on a fleet run (issue 21): `uabs experiment toy` with fleet.size = 2
(transfer RL and hover: CoMPS takes seconds more, 1 seed, 2 tasks x 3 episodes, every trajectory logged), then

  --trajectory: one line per UABS for the first and for the last episode of the task, each
  equal to that UABS's logged trajectory, first dashed and last solid, UABS u in
  traffic.sumo.gui.fleet_rgba's u-th colour (the binary's default, and a user's colours
  given with --set, read back from the run's config.json; the tool's copy of the default
  when config.json has none), distinct per UABS, its start marked at p_u[0];
  the packets figure: per UABS a thin line, UABS u's mean packets per task;
  one UABS (fleet.size = 1): the two lines of before (first grey, last red), no per-UABS lines.

    test_fleet_figures.py UABS_BINARY
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from live_util import plot_python

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOL = os.path.join(ROOT, "tools", "plot_results.py")
UABS = None
U = 2
TASK = 1
USER_RGBA = [[10, 20, 30, 255], [40, 50, 60, 255]]
TAB = {"tab:gray": [0x7F, 0x7F, 0x7F, 255], "tab:red": [0xD6, 0x27, 0x28, 255]}  # matplotlib's tab10
PLOT_PYTHON = None
DEFAULT_SUMOCFG = os.path.join(ROOT, "sumo_scenarios", "default", "default.sumocfg")




def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        raise AssertionError("%s failed (%d):\n%s" % (" ".join(cmd), r.returncode, r.stdout[-3000:]))
    return r.stdout


def experiment(out, *sets):
    args = [UABS, "experiment", "toy", "--methods", "transfer,hover", "--seeds", "1", "-K", "2", "-N", "3",
            "--set", "log.trajectories=\"all\"", "--out", out]
    for s in sets:
        args += ["--set", s]
    run(args)


def read_jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def plot(run_dir, prefix, *extra):
    dump = prefix + ".json"
    run([PLOT_PYTHON, TOOL, run_dir, "--out", prefix, "--dump-json", dump] + list(extra))
    with open(dump) as f:
        return json.load(f)


def rgba01(c):
    return [v / 255.0 for v in c]


class FleetFigures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="uabs_fleet_figs_")
        cls.fleet = os.path.join(cls.tmp, "fleet")
        cls.coloured = os.path.join(cls.tmp, "coloured")
        cls.single = os.path.join(cls.tmp, "single")
        experiment(cls.fleet, "fleet.size=%d" % U)
        # the sumo section is checked whole once a key of it is set: it needs a scenario, which the toy never starts
        experiment(cls.coloured, "fleet.size=%d" % U, "scenario.sumo.traffic.sumo.gui.fleet_rgba=%s" % json.dumps(USER_RGBA),
                   "scenario.sumo.traffic.sumo.sumocfg=\"%s\"" % DEFAULT_SUMOCFG)
        experiment(cls.single)
        preset = json.loads(run([UABS, "preset", "urban"]))
        cls.default_rgba = preset["scenario"]["sumo"]["traffic"]["sumo"]["gui"]["fleet_rgba"]

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def episodes(self, run_dir):
        lines = read_jsonl(os.path.join(run_dir, "transfer", "seed_0", "episodes.jsonl"))
        return {e["episode"]: e for e in lines if e["task"] == TASK}

    def check_fleet_trajectories(self, run_dir, rgba):
        prefix = os.path.join(self.tmp, os.path.basename(run_dir) + "_fig")
        dump = plot(run_dir, prefix, "--trajectory", "transfer:0:%d" % TASK)
        with open(prefix + "_trajectory.png", "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertGreater(os.path.getsize(prefix + "_trajectory.png"), 5000)
        logged = self.episodes(run_dir)
        first, last = min(logged), max(logged)
        self.assertEqual(dump["episodes"], [first, last])
        lines = {l["gid"]: l for l in dump["lines"]}
        drawn = sorted(g for g in lines if g.startswith("trajectory:"))
        self.assertEqual(drawn, sorted("trajectory:%d:%d" % (n, u) for n in (first, last) for u in range(U)))
        for n, style in ((first, "--"), (last, "-")):
            colours = []
            for u in range(U):
                line = lines["trajectory:%d:%d" % (n, u)]
                self.assertEqual(line["xy"], [[float(x), float(y)] for x, y in logged[n]["uabs"][u]["trajectory"]])
                self.assertEqual(line["linestyle"], style)
                self.assertEqual(line["colour"], rgba01(rgba[u]))
                colours.append(tuple(line["colour"]))
            self.assertEqual(len(set(colours)), U, "one colour per UABS")
        for u in range(U):
            self.assertEqual(lines["start:%d" % u]["xy"], [logged[first]["uabs"][u]["trajectory"][0]])
            self.assertIn("UABS %d" % u, lines["trajectory:%d:%d" % (last, u)]["label"])
        self.assertLess(lines["trajectory:%d:0" % first]["linewidth"], lines["trajectory:%d:0" % last]["linewidth"])

    def test_fleet_trajectory_default_colours(self):
        """The toy's config.json has no SUMO section (scenario.sumo null): the tool's copy of the default."""
        with open(os.path.join(self.fleet, "config.json")) as f:
            self.assertIsNone(json.load(f)["scenario"]["sumo"])
        self.check_fleet_trajectories(self.fleet, self.default_rgba)

    def test_fleet_trajectory_without_colours_in_config(self):
        """A SUMO section without fleet_rgba (a folder from before the key): the tool's copy of the default."""
        old = os.path.join(self.tmp, "old")
        shutil.copytree(self.coloured, old)
        with open(os.path.join(old, "config.json")) as f:
            config = json.load(f)
        del config["scenario"]["sumo"]["traffic"]["sumo"]["gui"]["fleet_rgba"]
        with open(os.path.join(old, "config.json"), "w") as f:
            json.dump(config, f)
        self.check_fleet_trajectories(old, self.default_rgba)

    def test_fleet_trajectory_users_colours(self):
        with open(os.path.join(self.coloured, "config.json")) as f:
            config = json.load(f)
        self.assertEqual(config["scenario"]["sumo"]["traffic"]["sumo"]["gui"]["fleet_rgba"], USER_RGBA)
        self.check_fleet_trajectories(self.coloured, USER_RGBA)

    def test_fleet_packets_per_uabs(self):
        dump = plot(self.fleet, os.path.join(self.tmp, "fleet_packets"))
        self.assertTrue(os.path.exists(os.path.join(self.tmp, "fleet_packets_packets.png")))
        tasks = read_jsonl(os.path.join(self.fleet, "transfer", "seed_0", "tasks.jsonl"))
        lines = {l["gid"]: l for l in dump["lines"]}
        self.assertEqual(sorted(g for g in lines if g.startswith("uabs:transfer:")), ["uabs:transfer:%d" % u for u in range(U)])
        for u in range(U):
            want = [[float(t["task"]), float(t["uabs"][u]["mean_packets"])] for t in sorted(tasks, key=lambda t: t["task"])]
            self.assertEqual(lines["uabs:transfer:%d" % u]["xy"], want)
        # the per-UABS lines add up to the fleet's own
        total = [sum(lines["uabs:transfer:%d" % u]["xy"][i][1] for u in range(U)) for i in range(len(tasks))]
        for t, v in zip(sorted(tasks, key=lambda t: t["task"]), total):
            self.assertAlmostEqual(v, t["mean_packets"], delta=0.01)

    def test_one_uabs_as_before(self):
        dump = plot(self.single, os.path.join(self.tmp, "single_fig"), "--trajectory", "transfer:0:%d" % TASK)
        logged = self.episodes(self.single)
        first, last = min(logged), max(logged)
        lines = {l["gid"]: l for l in dump["lines"]}
        self.assertEqual(sorted(lines), sorted(["trajectory:%d:0" % first, "trajectory:%d:0" % last, "start:0"]))
        for n, colour in ((first, "tab:gray"), (last, "tab:red")):
            line = lines["trajectory:%d:0" % n]
            self.assertEqual(line["xy"], [[float(x), float(y)] for x, y in logged[n]["trajectory"]])
            self.assertEqual(line["linestyle"], "-")
            self.assertEqual(line["linewidth"], 1.6)
            self.assertEqual(line["colour"], rgba01(TAB[colour]))
        packets = plot(self.single, os.path.join(self.tmp, "single_packets"))
        self.assertEqual([l for l in packets["lines"] if l["gid"].startswith("uabs:")], [])


if __name__ == "__main__":
    if len(sys.argv) < 2 or not os.access(sys.argv[1], os.X_OK):
        sys.exit("usage: test_fleet_figures.py UABS_BINARY (got %s)" % sys.argv[1:])
    UABS = os.path.abspath(sys.argv.pop(1))
    PLOT_PYTHON = plot_python()
    if PLOT_PYTHON is None:
        print("SKIP: no python3 with matplotlib (python3-matplotlib) for tools/plot_results.py")
        sys.exit(77)
    unittest.main()
