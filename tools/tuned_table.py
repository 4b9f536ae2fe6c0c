#!/usr/bin/env python3
"""Issue 19's seeds 0-9 tables: every learner at its best, one run folder per tuned learner.

    python3 tools/tuned_table.py OUT/<cell> [OUT/<cell> ...] [--spaces tools/tune] [--studies docs/results/tune]

OUT/<cell>/ is what tools/tune/tuned_runs.sh writes: OUT/<cell>/<learner>/ a `uabs experiment`
run folder per tuned learner (conventional|transfer|comps x reinforce|ppo, each one method
with its own tuned settings), OUT/<cell>/references/ (hover, greedy, random, centroid) and,
where it ran (the urban cell), OUT/<cell>/paper/: conventional, transfer and CoMPS with the
paper's own settings (preset urban-paper), shown as rows "<method> (urban-paper)" beside
the tuned learners, and compared with the tuned ones.
The folders of one cell are different runs, so this script pairs them by seed itself; it
first checks that the same seed ran the same tasks in every folder (each pair's tasks.jsonl:
task index, task_id and description, the scenario file by its name; heldout.jsonl: the
held-out task ids) and stops naming the two pairs when they differ.

Per cell it prints four Markdown tables:
  1. per learner (and reference) the packets per episode over tasks i >= skip (skip from
     summary.json, as tools/results_table.py), mean +- std over seeds (per seed: the mean of
     tasks.jsonl's mean_packets over tasks i >= skip, checked against summary.json), the
     fraction of greedy as a ratio of means over the seeds both ran (summary.json's
     ratio_to_greedy is the same ratio inside one folder), the winner's tuning score (seeds
     100-102, tools/tune.py over STUDIES/<space>/trials.jsonl) and the tuned settings in
     short form, read from the folder's config.json (the keys the learner's space declares;
     the script stops if they differ from the study's winner: the folder ran other settings);
  2. paired comparisons by seed (mean difference, std, wins, exact sign-flip p over the 2^n
     sign patterns, tools/live_summary.py): each CoMPS variant minus each transfer variant,
     the best CoMPS minus the best transfer, the best CoMPS minus hover, and every learner
     minus hover. "Best" of a learner's REINFORCE and PPO task phases is the one whose
     study winner has the higher tuning score (seeds 100-102); seeds 0-9 never choose it;
  3. the held-out evaluation (summary.json "heldout", after the last stream position of
     heldout.after) per learner and n, and CoMPS minus transfer on it, paired by seed;
  4. CPU seconds per (seed, method) pair (summary.json cpu_seconds_per_pair, the held-out
     evaluation's heldout_cpu_seconds_per_pair) and wall seconds per pair.
A folder not there, or without summary.json (or with missing_pairs), is a row "not run yet";
a folder that is there but broken (unreadable JSON, other methods, numbers that disagree
with its own pairs) stops the script with its name.
"""
import argparse
import json
import math
import os
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import tune  # noqa: E402  (the study's winners)
from live_summary import mean_std, sign_flip_p  # noqa: E402

ROOT = os.path.dirname(HERE)
LEARNERS = ["conventional-reinforce", "transfer-reinforce", "comps-reinforce",
            "conventional-ppo", "transfer-ppo", "comps-ppo"]
REFERENCES = ["hover", "greedy", "random", "centroid"]
PAPER = ["conventional", "transfer", "comps"]  # OUT/<cell>/paper/, preset urban-paper
SHORT = {"reinforce.learning_rate": "eta", "reinforce.returns": "returns", "reinforce.optimizer.kind": "opt",
         "reinforce.optimizer.max_gradient_norm": "clip", "reinforce.entropy_bonus": "entropy",
         "encoder.kind": "enc", "comps.inner_learning_rate": "inner_eta", "comps.inner_step": "inner",
         "comps.meta_learning_rate": "meta_eta", "comps.meta_iterations": "I_meta", "comps.meta_batch_tasks": "B",
         "comps.meta_optimizer.kind": "meta_opt", "comps.skilled": "skilled", "reinforce.ppo.epochs": "ppo_epochs",
         "reinforce.ppo.clip": "ppo_clip", "reinforce.ppo.gae_lambda": "gae_lambda"}
NOT_SHOWN = {"reinforce.task_phase"}  # the learner's name says it


def fail(msg):
    sys.exit("tuned_table: " + msg)


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")


def read_jsonl(path):
    out, k = [], 0
    try:
        with open(path) as f:
            for k, line in enumerate(f, 1):
                if line.strip():
                    out.append(json.loads(line))
    except (OSError, ValueError) as e:
        fail(f"{path}:{k}: {e}")
    return out


def flatten(node, prefix=""):
    out = {}
    for k, v in node.items():
        if isinstance(v, dict):
            out.update(flatten(v, prefix + k + "."))
        else:
            out[prefix + k] = v
    return out


def same_value(a, b):
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
    return a == b


def signature(line):
    """What makes a task the same task: its index, id and description (scenario by file name)."""
    d = dict(line.get("description", {}))
    if isinstance(d.get("scenario"), str):
        d["scenario"] = os.path.basename(d["scenario"])
    return (line["task"], line.get("task_id"), json.dumps(d, sort_keys=True))


def read_pair(folder):
    """A finished pair: its tasks' signatures and mean packets, its held-out lines."""
    lines = read_jsonl(os.path.join(folder, "tasks.jsonl"))
    try:
        lines.sort(key=lambda t: t["task"])
        tasks = [(signature(t), t["mean_packets"]) for t in lines]
    except (KeyError, TypeError) as e:
        fail(f"{folder}/tasks.jsonl: a line without {e}")
    path = os.path.join(folder, "heldout.jsonl")
    held = read_jsonl(path) if os.path.exists(path) else []
    return {"tasks": tasks, "heldout": held}


def load_folder(path, methods):
    """{"state": missing | unfinished | done, ...}; stops on a broken folder."""
    if not os.path.isdir(path):
        return {"state": "missing", "path": path}
    config = read_json(os.path.join(path, "config.json"))
    ran = config.get("experiment", {}).get("methods")
    if not isinstance(ran, list) or sorted(ran) != sorted(methods):
        fail(f"{path}: runs the methods {ran}, expected {methods}")
    seeds = config["experiment"].get("seeds", [])
    pairs = {}
    for m in methods:
        for s in seeds:
            folder = os.path.join(path, m, f"seed_{s}")
            if os.path.exists(os.path.join(folder, "done.json")):
                pairs.setdefault(m, {})[s] = read_pair(folder)
    f = {"path": path, "config": config, "pairs": pairs, "expected": len(seeds) * len(methods),
         "done_pairs": sum(len(v) for v in pairs.values()), "state": "unfinished"}
    summary_path = os.path.join(path, "summary.json")
    if os.path.exists(summary_path):
        s = read_json(summary_path)
        if "missing_pairs" not in s:
            f["summary"], f["state"] = s, "done"
            check_summary(f, methods)
    return f


def check_summary(f, methods):
    s = f["summary"]
    if not isinstance(s.get("methods"), dict) or sorted(s["methods"]) != sorted(methods):
        fail(f"{f['path']}/summary.json: methods {sorted(s.get('methods') or [])}, expected {sorted(methods)}")
    skip = s.get("skip_tasks", 10)
    for m in methods:
        vals = stream_values(f, m, skip)
        row = s["methods"][m]
        mean = statistics.fmean(vals.values()) if vals else float("nan")
        if len(vals) != row.get("seeds") or abs(mean - row["tasks_from_skip"]["mean"]) > 6e-4:
            fail(f"{f['path']}: summary.json says {m} {row['tasks_from_skip']['mean']} over {row.get('seeds')} seeds, "
                 f"its pairs' tasks.jsonl {mean:.3f} over {len(vals)}: the summary is not of these pairs")


def stream_values(f, method, skip):
    """Per seed: the mean over tasks i >= skip of the task's mean packets (all tasks if K <= skip)."""
    out = {}
    for seed, pair in f["pairs"].get(method, {}).items():
        means = [m for _, m in pair["tasks"]]
        start = skip if len(means) > skip else 0
        if means:
            out[seed] = statistics.fmean(means[start:])
    return out


def heldout_values(f, method, after):
    """Per seed and n: the mean over held-out tasks of the packets after n episodes from the
    initialisation after stream task `after`."""
    out = {}
    for seed, pair in f["pairs"].get(method, {}).items():
        cells = {}
        for h in pair["heldout"]:
            if h["after_task"] == after:
                cells.setdefault(h["episodes_n"], []).append(h["packets"])
        for n, v in cells.items():
            out.setdefault(n, {})[seed] = statistics.fmean(v)
    return out


def check_same_tasks(folders):
    """Stops unless every finished pair of the cell ran, seed by seed, the same tasks."""
    first = {}  # seed -> (where, tasks, held-out ids)
    for f in folders:
        for m, by_seed in f.get("pairs", {}).items():
            for seed, pair in by_seed.items():
                where = os.path.join(f["path"], m, f"seed_{seed}")
                held = sorted({(h["heldout_task"], h.get("heldout_id")) for h in pair["heldout"]})
                tasks = [sig for sig, _ in pair["tasks"]]
                if seed not in first:
                    first[seed] = (where, tasks, held)
                    continue
                w0, t0, h0 = first[seed]
                if tasks != t0:
                    k = next((i for i, (a, b) in enumerate(zip(tasks, t0)) if a != b), min(len(tasks), len(t0)))
                    fail(f"{where} and {w0} ran different tasks on seed {seed} (first difference at task {k}: "
                         f"{tasks[k] if k < len(tasks) else 'none'} against {t0[k] if k < len(t0) else 'none'}); "
                         "the folders of one cell must share their tasks seed by seed")
                if held and h0 and held != h0:
                    fail(f"{where} and {w0} ran different held-out tasks on seed {seed}: {held} against {h0}")


def paired(a, b):
    """a minus b over the seeds both ran: seeds, mean, std, a's wins, exact sign-flip p."""
    seeds = sorted(set(a) & set(b))
    if not seeds:
        return None
    d = [a[s] - b[s] for s in seeds]
    mean, std = mean_std(d)
    return {"seeds": len(d), "mean": mean, "std": std, "wins": sum(x > 0 for x in d), "p": sign_flip_p(d)}


def not_run(f):
    if f["state"] == "missing":
        return "not run yet (no folder)"
    return f"not run yet (unfinished: {f['done_pairs']} of {f['expected']} pairs done)"


def short(v):
    if v is None:
        return "null"
    if isinstance(v, float):
        return "%.3g" % v
    return str(v)


class Cell:
    def __init__(self, path, spaces, studies):
        self.path, self.label = path, os.path.basename(os.path.normpath(path))
        self.folders = {n: load_folder(os.path.join(path, n), [n.split("-")[0]]) for n in LEARNERS}
        self.refs = load_folder(os.path.join(path, "references"), REFERENCES)
        paper = os.path.join(path, "paper")
        self.paper = load_folder(paper, PAPER) if os.path.isdir(paper) else None
        self.rows = LEARNERS + ([f"{m} (urban-paper)" for m in PAPER] if self.paper else [])
        every = list(self.folders.values()) + [self.refs] + ([self.paper] if self.paper else [])
        names = {f["config"].get("name") for f in every if "config" in f and f is not self.paper}
        if len(names) > 1:
            fail(f"{path}: the folders run different presets {sorted(names)}")
        self.preset = names.pop() if names else self.label
        skips = {f["summary"].get("skip_tasks", 10) for f in every if f["state"] == "done"}
        if len(skips) > 1:
            fail(f"{path}: the folders' summaries skip different numbers of tasks {sorted(skips)}")
        self.skip = skips.pop() if skips else 10
        check_same_tasks(every)
        self.space_name = "toy" if self.preset == "toy" else "urban"  # as tools/tune/tuned_runs.sh
        self.space = tune.load_space(os.path.join(spaces, self.space_name + ".json"))
        self.study = os.path.join(studies, self.space_name)
        self.study_label = os.path.relpath(self.study, ROOT) if self.study.startswith(ROOT + os.sep) else self.study
        self.tasks = max((len(p["tasks"]) for f in every for by_seed in f.get("pairs", {}).values()
                          for p in by_seed.values()), default=0)
        rows = tune.read_rows(self.study) if os.path.exists(os.path.join(self.study, "trials.jsonl")) else []
        self.winners = tune.winners(rows)
        for n, f in self.folders.items():
            self.check_winner(n, f)

    def check_winner(self, learner, f):
        if "config" not in f:
            return
        phase = f["config"].get("reinforce", {}).get("task_phase", "reinforce")
        if phase != learner.split("-")[1]:  # e.g. a "-ppo" folder run without its --set options
            fail(f"{f['path']}: ran reinforce.task_phase = {phase!r}, the folder's name says {learner.split('-')[1]!r}")
        w = self.winners.get(learner)
        if w is None:
            return
        ran = flatten(f["config"])
        for k, v in tune.tuned_keys(self.space, learner, w["keys"]).items():
            if k not in ran or not same_value(ran[k], v):
                fail(f"{f['path']}: ran {k} = {ran.get(k)!r}, the study's winner (trial {w['trial']} of "
                     f"{self.study}) has {v!r}: the folder is not the tuned run (re-run tuned_runs.sh)")

    def folder(self, name):
        """A row's folder and method: a reference, a tuned learner or a paper row."""
        if name in REFERENCES:
            return self.refs, name
        if name.endswith(" (urban-paper)"):
            return self.paper, name.split(" ")[0]
        return self.folders[name], name.split("-")[0]

    def values(self, name):
        f, m = self.folder(name)
        return stream_values(f, m, self.skip) if f["state"] == "done" else None

    def best(self, method):
        """The task phase whose study winner scored higher on the tuning seeds, or None."""
        scored = [(self.winners[n]["score"], n) for n in (method + "-reinforce", method + "-ppo") if n in self.winners]
        return max(scored)[1] if scored else None

    def shown_keys(self, learner):
        f = self.folders[learner]
        keys = tune.tuned_keys(self.space, learner, flatten(f["config"])) if "config" in f else {}
        return {k: v for k, v in keys.items() if k not in NOT_SHOWN}

    def settings(self, learner):
        """The folder's settings, or (no folder yet) the study winner's that it will run."""
        keys, prefix = self.shown_keys(learner), ""
        if not keys and learner in self.winners:
            keys = {k: v for k, v in tune.tuned_keys(self.space, learner, self.winners[learner]["keys"]).items()
                    if k not in NOT_SHOWN}
            prefix = "to run: "
        return prefix + ", ".join(f"{SHORT.get(k, k)}={short(v)}" for k, v in keys.items()) if keys else "-"

    def tasks_note(self):
        """The stream's tasks the tables average over."""
        return f"tasks i >= {self.skip}" if self.tasks > self.skip else f"all {self.tasks} tasks (K <= skip = {self.skip})"


def pm(v):
    return "%.1f +- %.1f" % mean_std(v.values())


def comparison_row(label, a, b, need):
    """A row "a minus b" (or why there is none: `need` names the folders behind a and b)."""
    if a is None or b is None:
        missing = [n for n, v in zip(need, (a, b)) if v is None]
        return f"| {label} | not run yet ({', '.join(missing)}) | | | | |"
    p = paired(a, b)
    if p is None:
        return f"| {label} | no seed in common | | | | |"
    return "| %s | %d | %+.1f | %.1f | %d/%d | %.3f |" % (label, p["seeds"], p["mean"], p["std"], p["wins"], p["seeds"], p["p"])


def table_learners(c):
    greedy = c.values("greedy")
    out = ["| learner | seeds | packets/episode, %s | fraction of greedy | tuning score (seeds 100-102) | tuned settings |" % c.tasks_note(),
           "|---|---|---|---|---|---|"]
    for name in c.rows + REFERENCES:
        f = c.folder(name)[0]
        w = c.winners.get(name)
        fixed = name in REFERENCES or name not in LEARNERS
        score = "%.1f (trial %d)" % (w["score"], w["trial"]) if w else ("-" if fixed else "no scored trial")
        sets = "preset" if fixed else c.settings(name)
        v = c.values(name)
        if v is None:
            out.append(f"| {name} | {not_run(f)} | | | {score} | {sets} |")
            continue
        seeds = sorted(set(v) & set(greedy)) if greedy else []
        frac = ("%.3f" % (statistics.fmean(v[s] for s in seeds) / statistics.fmean(greedy[s] for s in seeds))
                if seeds and statistics.fmean(greedy[s] for s in seeds) > 0 else "-")
        out.append(f"| {name} | {len(v)} | {pm(v)} | {frac} | {score} | {sets} |")
    out.append("")
    shown = {k for n in LEARNERS for k in c.shown_keys(n)} | {k for w in c.winners.values() for k in w["keys"]}
    out.append("(mean +- std over seeds of each seed's mean over %s of the packets per episode; fraction "
               "of greedy: the ratio of the means over the seeds both ran; tuning score: the study winner's mean "
               "packets on the tuning seeds, %s; settings: the keys of the learner's search space as the folder "
               "ran them: %s)" % (c.tasks_note(), c.study_label,
                                  ", ".join(f"{v} = {k}" for k, v in SHORT.items() if k in shown) or "none"))
    return out


def table_paired(c):
    out = ["| comparison (A - B, paired by seed) | seeds | mean difference | std | A wins | sign-flip p |",
           "|---|---|---|---|---|---|"]
    v = {n: c.values(n) for n in LEARNERS + ["hover"]}
    for a in ("comps-reinforce", "comps-ppo"):
        for b in ("transfer-reinforce", "transfer-ppo"):
            out.append(comparison_row(f"{a} - {b}", v[a], v[b], (a, b)))
    bc, bt = c.best("comps"), c.best("transfer")
    if bc and bt:
        out.append(comparison_row(f"best CoMPS ({bc}) - best transfer ({bt})", v[bc], v[bt], (bc, bt)))
    else:
        out.append("| best CoMPS - best transfer | no scored trial of CoMPS or transfer in %s | | | | |" % c.study_label)
    if bc:
        out.append(comparison_row(f"best CoMPS ({bc}) - hover", v[bc], v["hover"], (bc, "references")))
    for a in LEARNERS:
        out.append(comparison_row(f"{a} - hover", v[a], v["hover"], (a, "references")))
    if c.paper:  # the paper's settings against the tuned ones, and against each other
        pv = {m: c.values(f"{m} (urban-paper)") for m in PAPER}
        for m in PAPER:
            if c.best(m):
                out.append(comparison_row(f"best {m} ({c.best(m)}) - {m} (urban-paper)", v[c.best(m)], pv[m],
                                          (c.best(m), "paper")))
        out.append(comparison_row("comps (urban-paper) - transfer (urban-paper)", pv["comps"], pv["transfer"],
                                  ("paper", "paper")))
        out.append(comparison_row("comps (urban-paper) - hover", pv["comps"], v["hover"], ("paper", "references")))
    out.append("")
    out.append("(packets/episode over %s; exact two-sided sign-flip p over the 2^seeds sign patterns; "
               "best: of a learner's REINFORCE and PPO task phases the one whose study winner scored higher on "
               "the tuning seeds 100-102, never chosen on seeds 0-9)" % c.tasks_note())
    return out


def heldout_after(c):
    afters = {r["after_task"] for f in c.folders.values() if f["state"] == "done"
              for r in f["summary"].get("heldout", {}).get("rows", [])}
    return max(afters) if afters else None


def table_heldout(c):
    after = heldout_after(c)
    if after is None:
        return ["(no held-out evaluation in a finished learner folder)"]
    h = {n: heldout_values(*c.folder(n), after) if c.folder(n)[0]["state"] == "done" else None for n in c.rows}
    ns = sorted({n for v in h.values() if v for n in v})
    out = ["| learner (after task %d) | %s |" % (after, " | ".join(f"n = {n}" for n in ns)), "|---|" + "---|" * len(ns)]
    for name in c.rows:
        if h[name] is None:
            out.append(f"| {name} | {not_run(c.folder(name)[0])} |" + " |" * (len(ns) - 1))
        else:
            out.append("| %s | %s |" % (name, " | ".join(pm(h[name][n]) if n in h[name] else "-" for n in ns)))
    out += ["", "| CoMPS - transfer, held out (after task %d) | %s |" % (after, " | ".join(f"n = {n}" for n in ns)),
            "|---|" + "---|" * len(ns)]
    combos = [(a, b) for a in ("comps-reinforce", "comps-ppo") for b in ("transfer-reinforce", "transfer-ppo")]
    if c.best("comps") and c.best("transfer"):
        combos.append((c.best("comps"), c.best("transfer")))
    for k, (a, b) in enumerate(combos):
        label = f"{a} - {b}" if k < 4 else f"best CoMPS ({a}) - best transfer ({b})"
        if h[a] is None or h[b] is None:
            out.append(f"| {label} | not run yet |" + " |" * (len(ns) - 1))
            continue
        cells = []
        for n in ns:
            p = paired(h[a].get(n, {}), h[b].get(n, {}))
            cells.append("%+.1f, %d/%d, p %.3f" % (p["mean"], p["wins"], p["seeds"], p["p"]) if p else "-")
        out.append("| %s | %s |" % (label, " | ".join(cells)))
    out.append("")
    out.append("(packets of one episode after n episodes on the held-out tasks from the initialisation after stream "
               "task %d, mean over the held-out tasks per seed, then mean +- std over seeds; differences: mean, "
               "A's wins over the seeds, exact sign-flip p)" % after)
    return out


def table_cpu(c):
    out = ["| learner / method | pairs | CPU s/pair | held-out CPU s/pair | wall s/pair |", "|---|---|---|---|---|"]

    def cell(row, key):
        return "%.1f" % row[key] if row.get(key) is not None else "-"

    for name in c.rows + REFERENCES:
        f, m = c.folder(name)
        if f["state"] != "done":
            out.append(f"| {name} | {not_run(f)} | | | |")
            continue
        row = f["summary"]["methods"][m]
        out.append("| %s | %d | %s | %s | %s |" % (name, row.get("seeds", 0), cell(row, "cpu_seconds_per_pair"),
                                                  cell(row, "heldout_cpu_seconds_per_pair"), cell(row, "wall_seconds_per_pair")))
    out.append("")
    out.append("(summary.json: CPU seconds of the pair's own thread per (seed, method) pair, the stream's episodes "
               "and updates; the held-out evaluation's; wall seconds per pair, which depend on what else ran)")
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("cells", nargs="+", metavar="OUT/<cell>")
    ap.add_argument("--spaces", default=os.path.join(ROOT, "tools", "tune"), help="the search spaces, <space>.json")
    ap.add_argument("--studies", default=os.path.join(ROOT, "docs", "results", "tune"),
                    help="the studies' scores, <space>/trials.jsonl")
    a = ap.parse_args(argv)
    for path in a.cells:
        if not os.path.isdir(path):
            fail(f"{path}: no such cell folder")
        c = Cell(path, a.spaces, a.studies)
        print(f"## {c.label} (preset {c.preset}; settings tuned in {c.study_label})\n")
        for t in (table_learners, table_paired, table_heldout, table_cpu):
            print("\n".join(t(c)) + "\n")


if __name__ == "__main__":
    main()
