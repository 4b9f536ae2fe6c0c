#!/usr/bin/env python3
"""tools/tuned_table.py on small synthetic OUT/<cell>/<learner>/ folders (the shapes of a real
`uabs experiment` run folder: config.json, summary.json, <method>/seed_<s>/{tasks.jsonl,
heldout.jsonl, done.json}) with hand-made numbers, against hand-computed values:

  seeds 0-9, K = 3 tasks, skip = 1 (task 0 is far off on purpose: it must not count);
  per seed, the mean over tasks 1-2:  comps-reinforce 26 (seed 9: 24), transfer-reinforce 20,
  transfer-ppo 25, hover 10, greedy 50;  conventional-reinforce unfinished, comps-ppo absent.
  Tuning scores: comps-reinforce 60 > comps-ppo 50, transfer-reinforce 45 > transfer-ppo 40,
  so the best transfer is transfer-reinforce although transfer-ppo is higher on seeds 0-9.

  comps-reinforce - transfer-ppo: +1 on nine seeds, -1 on one: mean 0.8, sample std
  sqrt((9 * 0.2^2 + 1.8^2) / 9) = 0.632, 9/10 wins, sign-flip p = (1 + 10 + 10 + 1) / 2^10
  = 22/1024 = 0.021 (|sum| >= 8 needs at most one sign against the others);
  best CoMPS - best transfer = comps-reinforce - transfer-reinforce: 6 x 9 and 4: +5.8,
  10/10, p = 2/1024 = 0.002; fraction of greedy: 25.8 / 50 = 0.516, 25 / 50 = 0.500;
  held-out after task 2, n = 5: comps-reinforce 32, transfer-ppo 30 per seed: +2.0, p 0.002.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from live_util import write_json

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOL = os.path.join(ROOT, "tools", "tuned_table.py")
SEEDS = list(range(10))
ETA = {"comps-reinforce": 0.002, "transfer-reinforce": 0.003, "transfer-ppo": 0.004, "conventional-reinforce": 0.005}
SCORES = {"comps-reinforce": 60.0, "comps-ppo": 50.0, "transfer-reinforce": 45.0, "transfer-ppo": 40.0,
          "conventional-reinforce": 30.0}


def per_task(method_or_learner, seed):
    """The three tasks' mean packets of a pair."""
    if method_or_learner == "comps-reinforce":
        return [5.0, 26.0, 26.0] if seed < 9 else [5.0, 24.0, 24.0]
    return {"transfer-reinforce": [0.0, 20.0, 20.0], "transfer-ppo": [100.0, 20.0, 30.0],
            "conventional-reinforce": [0.0, 1.0, 1.0], "hover": [0.0, 10.0, 10.0], "greedy": [0.0, 50.0, 50.0],
            "random": [0.0, 12.0, 12.0], "centroid": [0.0, 40.0, 40.0], "paper-comps": [0.0, 14.0, 14.0],
            "paper-transfer": [0.0, 18.0, 18.0], "paper-conventional": [0.0, 2.0, 2.0]}[method_or_learner]


def heldout(learner, seed):
    """(after_task, n, held-out task) -> packets: after task 2 and n = 5 the numbers that count."""
    late = {"comps-reinforce": [30.0, 34.0], "transfer-ppo": [30.0, 30.0]}.get(learner, [25.0, 25.0])
    return [(a, n, h, (late[h] if (a, n) == (2, 5) else 99.0 * (a + 1))) for a in (0, 2) for n in (0, 5) for h in (0, 1)]




def make_folder(cell, name, methods, learner_keys, seeds_done, finished=True, preset="toy"):
    folder = os.path.join(cell, name)
    config = {"name": preset, "experiment": {"tasks": 3, "episodes": 2, "seeds": SEEDS, "methods": methods},
              "heldout": {"tasks": 2, "after": [0, 2], "episodes": [0, 5]}}
    for k, v in learner_keys.items():
        node = config
        for p in k.split(".")[:-1]:
            node = node.setdefault(p, {})
        node[k.split(".")[-1]] = v
    write_json(os.path.join(folder, "config.json"), config)
    summary = {"name": "toy", "tasks": 3, "episodes": 2, "skip_tasks": 1, "methods": {}, "paired": {},
               "heldout": {"tasks": 2, "rows": [], "paired": []}}
    for m in methods:
        key = {"references": m, "paper": "paper-" + m}.get(name, name)
        for s in seeds_done:
            pair = os.path.join(folder, m, f"seed_{s}")
            write_json(os.path.join(pair, "tasks.jsonl"), [
                {"method": m, "seed": s, "task": i, "task_id": "toy-%s" % ("clockwise", "counterclockwise")[i % 2],
                 "episodes": 2, "mean_packets": v, "packets": [v, v], "best_episode": 0,
                 "description": {"kind": "toy", "direction": "clockwise", "G": 3, "p_msg": 1.0}}
                for i, v in enumerate(per_task(key, s))], lines=True)
            write_json(os.path.join(pair, "heldout.jsonl"), [
                {"method": m, "seed": s, "after_task": a, "heldout_task": h, "heldout_id": "toy-h%d" % h,
                 "episodes_n": n, "packets": p} for a, n, h, p in heldout(key, s)], lines=True)
            write_json(os.path.join(pair, "done.json"), {"method": m, "seed": s, "seconds": 2.0, "cpu_seconds": 1.5})
        late = [sum(per_task(key, s)[1:]) / 2 for s in seeds_done]
        summary["methods"][m] = {"seeds": len(seeds_done), "tasks_from_skip": {"mean": round(sum(late) / len(late), 3), "std": 0.0},
                                 "wall_seconds_per_pair": 2.0, "cpu_seconds_per_pair": 12.5 if m == "comps" else 1.5,
                                 "heldout_cpu_seconds_per_pair": 0.25}
        summary["heldout"]["rows"] += [{"method": m, "after_task": a, "episodes_n": n, "seeds": 10, "mean": 0, "std": 0}
                                       for a in (0, 2) for n in (0, 5)]
    if finished:
        write_json(os.path.join(folder, "summary.json"), summary)


def make_cell(top):
    cell = os.path.join(top, "out", "toy")
    for learner in ("comps-reinforce", "transfer-reinforce", "transfer-ppo"):
        make_folder(cell, learner, [learner.split("-")[0]], {"reinforce.learning_rate": ETA[learner],
                                                             "reinforce.task_phase": learner.split("-")[1]}, SEEDS)
    make_folder(cell, "conventional-reinforce", ["conventional"], {"reinforce.learning_rate": ETA["conventional-reinforce"],
                                                                  "reinforce.task_phase": "reinforce"}, [0], finished=False)
    make_folder(cell, "references", ["hover", "greedy", "random", "centroid"], {}, SEEDS)
    rows = [{"learner": n, "trial": 3, "score": sc,
             "keys": {"reinforce.learning_rate": ETA.get(n, 0.1), "reinforce.task_phase": n.split("-")[1]}}
            for n, sc in SCORES.items()]
    write_json(os.path.join(top, "studies", "toy", "trials.jsonl"), rows, lines=True)
    return cell


def run(top, cell):
    return subprocess.run([sys.executable, TOOL, cell, "--spaces", os.path.join(ROOT, "tools", "tune"),
                           "--studies", os.path.join(top, "studies")], capture_output=True, text=True)


def row(out, label):
    """The cells of the first Markdown row whose first cell is `label`."""
    for line in out.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells and cells[0] == label:
            return cells
    raise AssertionError(f"no row {label!r} in:\n{out}")


class TunedTable(unittest.TestCase):
    def setUp(self):
        self.top = tempfile.mkdtemp(prefix="tuned_table_")
        self.cell = make_cell(self.top)

    def tearDown(self):
        shutil.rmtree(self.top)

    def table(self):
        r = run(self.top, self.cell)
        self.assertEqual(r.returncode, 0, r.stderr)
        return r.stdout

    def test_paired_difference_and_exact_sign_flip_p(self):
        out = self.table()
        self.assertEqual(row(out, "comps-reinforce - transfer-ppo")[1:], ["10", "+0.8", "0.6", "9/10", "0.021"])
        self.assertEqual(row(out, "comps-reinforce - hover")[1:], ["10", "+15.8", "0.6", "10/10", "0.002"])

    def test_best_is_chosen_on_the_tuning_scores(self):
        out = self.table()
        self.assertEqual(row(out, "best CoMPS (comps-reinforce) - best transfer (transfer-reinforce)")[1:],
                         ["10", "+5.8", "0.6", "10/10", "0.002"])

    def test_packets_and_fraction_of_greedy(self):
        out = self.table()
        self.assertEqual(row(out, "comps-reinforce")[1:5], ["10", "25.8 +- 0.6", "0.516", "60.0 (trial 3)"])
        self.assertEqual(row(out, "transfer-ppo")[1:4], ["10", "25.0 +- 0.0", "0.500"])
        self.assertEqual(row(out, "greedy")[3], "1.000")
        self.assertIn("eta=0.002", row(out, "comps-reinforce")[5])

    def test_heldout_and_cpu(self):
        out = self.table()
        held = [line for line in out.splitlines() if line.startswith("| comps-reinforce - transfer-ppo |")]
        self.assertEqual(held[1].split("|")[3].strip(), "+2.0, 10/10, p 0.002")  # n = 5, after task 2
        cpu = [line for line in out.splitlines() if line.startswith("| comps-reinforce | 10 | 12.5 |")]
        self.assertEqual(len(cpu), 1, out)

    def test_not_run_yet_rows(self):
        out = self.table()
        self.assertEqual(row(out, "comps-ppo")[1], "not run yet (no folder)")
        self.assertEqual(row(out, "conventional-reinforce")[1], "not run yet (unfinished: 1 of 10 pairs done)")
        self.assertEqual(row(out, "comps-ppo - hover")[1], "not run yet (comps-ppo)")

    def test_different_tasks_stop_the_script(self):
        path = os.path.join(self.cell, "transfer-ppo", "transfer", "seed_3", "tasks.jsonl")
        with open(path) as f:
            lines = [json.loads(x) for x in f]
        lines[2]["task_id"] = "toy-something-else"
        write_json(path, lines, lines=True)
        r = run(self.top, self.cell)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("ran different tasks on seed 3", r.stderr)
        self.assertIn(os.path.join("transfer-ppo", "transfer", "seed_3"), r.stderr)

    def test_a_folder_not_run_with_the_winner_settings_stops_the_script(self):
        path = os.path.join(self.cell, "transfer-ppo", "config.json")
        with open(path) as f:
            c = json.load(f)
        c["reinforce"]["learning_rate"] = 0.5
        write_json(path, c)
        r = run(self.top, self.cell)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("transfer-ppo: ran reinforce.learning_rate = 0.5", r.stderr)

    def test_a_folder_run_with_another_task_phase_stops_the_script(self):
        path = os.path.join(self.cell, "transfer-ppo", "config.json")
        with open(path) as f:
            c = json.load(f)
        c["reinforce"]["task_phase"] = "reinforce"
        write_json(path, c)
        r = run(self.top, self.cell)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("transfer-ppo: ran reinforce.task_phase = 'reinforce'", r.stderr)

    def test_the_paper_rows_beside_the_tuned_ones(self):
        self.assertNotIn("(urban-paper)", self.table())  # a cell without the paper's folder
        make_folder(self.cell, "paper", ["conventional", "transfer", "comps"], {}, SEEDS, preset="urban-paper")
        out = self.table()
        self.assertEqual(row(out, "comps (urban-paper)")[1:5], ["10", "14.0 +- 0.0", "0.280", "-"])
        self.assertEqual(row(out, "comps (urban-paper)")[5], "preset")
        self.assertEqual(row(out, "best comps (comps-reinforce) - comps (urban-paper)")[1:],
                         ["10", "+11.8", "0.6", "10/10", "0.002"])
        self.assertEqual(row(out, "comps (urban-paper) - transfer (urban-paper)")[1:],
                         ["10", "-4.0", "0.0", "0/10", "0.002"])
        held = [line for line in out.splitlines() if line.startswith("| comps (urban-paper) | 297.0 +- 0.0 | 25.0 +- 0.0 |")]
        self.assertEqual(len(held), 1, out)

    def test_a_broken_summary_names_its_folder(self):
        with open(os.path.join(self.cell, "transfer-reinforce", "summary.json"), "w") as f:
            f.write("{not json")
        r = run(self.top, self.cell)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn(os.path.join("transfer-reinforce", "summary.json"), r.stderr)


if __name__ == "__main__":
    unittest.main()
