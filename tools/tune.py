#!/usr/bin/env python3
"""A tuning study with equal budgets: random search over one declared space per learner.

    tools/tune.py SPACE.json --study DIR [--trials K] [--seeds 100,101,102]
                  [--slurm | --local] [--limit M] [--bin build/uabs] [sbatch options after --]
    tools/tune.py SPACE.json --study DIR --collect      # scores, trials.jsonl, winners.json
    tools/tune.py SPACE.json --study DIR --status       # done / running / todo, with an ETA

SPACE.json declares the base configuration (a preset, plus fixed keys: the budget),
the score (mean packets over tasks i >= from_task, over the tuning seeds) and, per learner
(a registered method and any fixed keys of its own, e.g. reinforce.task_phase), the space
of its keys: {"log_uniform": [lo, hi]}, {"uniform": [lo, hi]}, {"int_uniform": [lo, hi]},
{"int_log_uniform": [lo, hi]} or {"choice": [v1, v2, ...]}. Every learner gets the same K
trials and the same episode budget (the base's experiment.tasks x episodes x seeds).

Trial k of learner L is drawn from a generator seeded by (space seed, L, k) alone, so the
same space gives the same trials however often and wherever it is run (re-makeable), and
more trials extend a study without changing the first ones. Each trial is one folder,
DIR/trials/L/kkkk/ with config.json (the full overrides) and run/ (a `uabs experiment`
run folder: resumable pair by pair). Running the command again submits only the trials
without a finished run (resumable); a trial folder whose config.json differs from what the
space draws now stops the command (the space changed: use a new study folder).

Slurm: one job array, one trial per array task (one CPU), through tools/slurm/tune_job.sh.
Local: the trials run one after another on this machine. Nothing from SPACE.json reaches a
shell: learner names must be [a-z0-9_-], values are written into JSON files.
"""
import argparse
import json
import math
import os
import random
import re
import subprocess
import sys
import time

import compare_summaries  # tools/: the run folders' per-task lines

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
NAME = re.compile(r"^[a-z0-9_-]{1,64}$")


def fail(msg):
    sys.exit("tune: " + msg)


def load_space(path):
    try:
        with open(path) as f:
            space = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")
    for key in ("base", "learners"):
        if key not in space:
            fail(f"{path}: missing \"{key}\"")
    if not isinstance(space["base"], str) or not NAME.match(space["base"]):
        fail(f"{path}: base: a preset name (uabs preset --list)")
    if not isinstance(space["learners"], dict) or not space["learners"]:
        fail(f"{path}: \"learners\" must be a non-empty object")
    for name, spec in space["learners"].items():
        if not NAME.match(name):
            fail(f"{path}: learners.{name}: a learner name is [a-z0-9_-], at most 64 characters")
        if "method" not in spec:
            fail(f"{path}: learners.{name}: missing \"method\"")
        for key, dist in spec.get("space", {}).items():
            draw(dist, random.Random(0), f"{path}: learners.{name}.space.{key}")
    return space


def draw(dist, rng, where):
    """One value of a declared distribution."""
    if not isinstance(dist, dict) or len(dist) != 1:
        fail(f"{where}: a distribution is one of log_uniform, uniform, int_uniform, int_log_uniform, choice")
    (kind, arg), = dist.items()
    if kind == "choice":
        if not isinstance(arg, list) or not arg:
            fail(f"{where}: choice needs a non-empty list")
        return arg[rng.randrange(len(arg))]
    if not (isinstance(arg, list) and len(arg) == 2 and all(isinstance(x, (int, float)) for x in arg) and arg[0] <= arg[1]):
        fail(f"{where}: {kind} needs [lo, hi] with lo <= hi")
    lo, hi = arg
    if kind == "uniform":
        return rng.uniform(lo, hi)
    if kind == "int_uniform":
        return rng.randint(int(lo), int(hi))
    if kind in ("log_uniform", "int_log_uniform"):
        if lo <= 0:
            fail(f"{where}: {kind} needs lo > 0")
        x = math.exp(rng.uniform(math.log(lo), math.log(hi)))
        return int(round(x)) if kind == "int_log_uniform" else float(f"{x:.4g}")
    fail(f"{where}: unknown distribution {kind}")


def trial_overrides(space, name, k, seeds):
    """The keys of trial k of learner `name`: fixed keys, then the drawn ones (sorted)."""
    spec = space["learners"][name]
    rng = random.Random(f"{space.get('seed', 0)}/{name}/{k}")
    keys = dict(space.get("set", {}))
    keys.update(spec.get("set", {}))
    for key in sorted(spec.get("space", {})):
        keys[key] = draw(spec["space"][key], rng, f"learners.{name}.space.{key}")
    keys["experiment.methods"] = [spec["method"]]
    keys["experiment.seeds"] = seeds
    keys["experiment.workers"] = 1
    return keys


def nest(flat):
    out = {}
    for key, value in flat.items():
        node = out
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = value
    return out


def prepare(space, study, trials, seeds):
    """Writes (or checks) every trial's config.json; returns [(learner, k, folder)]."""
    out = []
    for name in space["learners"]:
        for k in range(trials):
            folder = os.path.join(study, "trials", name, f"{k:04d}")
            keys = trial_overrides(space, name, k, seeds)
            config = {"preset": space["base"]}
            config.update(nest(keys))
            doc = {"learner": name, "trial": k, "keys": keys, "config": config}
            path = os.path.join(folder, "trial.json")
            if os.path.exists(path):
                with open(path) as f:
                    if json.load(f) != doc:
                        fail(f"{path}: this trial was drawn differently (the space changed): use a new --study folder")
            else:
                os.makedirs(folder, exist_ok=True)
                write_json(os.path.join(folder, "config.json"), config)
                write_json(path, doc)
            out.append((name, k, folder))
    return out


def write_json(path, obj):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(obj, f, indent=1)
        f.write("\n")
    os.replace(tmp, path)


def finished(folder):
    return os.path.exists(os.path.join(folder, "run", "summary.json"))


def score(space, folder):
    """Mean over seeds and tasks i >= from_task of the task's mean packets; None if unfinished."""
    if not finished(folder):
        return None
    start = space.get("score", {}).get("from_task", 10)
    values, seeds = [], set()
    for (_, seed), tasks in compare_summaries.task_lines(os.path.join(folder, "run")).items():
        scored = [t["mean_packets"] for t in tasks if t["task"] >= start]
        values += scored
        if scored:
            seeds.add(int(seed.removeprefix("seed_")))
    return {"score": sum(values) / len(values), "tasks_scored": len(values), "seeds": sorted(seeds)} if values else None


def run_local(uabs, todo, log):
    for i, (name, k, folder) in enumerate(todo):
        t0 = time.time()
        write_json(os.path.join(folder, "timing.json"), {"start": t0})
        with open(os.path.join(folder, "uabs.out"), "w") as out:
            rc = subprocess.call([uabs, "experiment", os.path.join(folder, "config.json"), "--out",
                                  os.path.join(folder, "run")], stdout=out, stderr=subprocess.STDOUT)
        write_json(os.path.join(folder, "timing.json"), {"start": t0, "end": time.time(), "exit": rc})
        log(f"{name} trial {k}: exit {rc} in {time.time() - t0:.0f} s ({i + 1}/{len(todo)})")
        if rc != 0:
            fail(f"{folder}: uabs experiment failed (exit {rc}); see {folder}/uabs.out")


def submit_slurm(uabs, study, todo, sbatch_args):
    os.makedirs(os.path.join(study, "slurm"), exist_ok=True)
    jobs = os.path.join(study, "slurm", f"jobs-{int(time.time() * 1000)}.txt")
    with open(jobs, "w") as f:
        for _, _, folder in todo:
            f.write(os.path.abspath(folder) + "\n")
            if os.path.exists(os.path.join(folder, "timing.json")):  # queued again: waiting, not failed
                os.replace(os.path.join(folder, "timing.json"), os.path.join(folder, "timing.previous.json"))
    sbatch = os.environ.get("SBATCH", "sbatch")
    cmd = [sbatch, "--parsable", "--job-name=uabs-tune", "--ntasks=1", "--cpus-per-task=1",
           f"--array=0-{len(todo) - 1}", f"--output={os.path.abspath(study)}/slurm/trial-%A_%a.out", *sbatch_args,
           os.path.join(HERE, "slurm", "tune_job.sh"), os.path.abspath(uabs), jobs]
    job = subprocess.check_output(cmd, text=True).strip().split(";")[0]
    print(f"tune: job array {job}: {len(todo)} trials (list {jobs})")
    return job


def collect(space, trials):
    rows = []
    for name, k, folder in trials:
        with open(os.path.join(folder, "trial.json")) as f:
            doc = json.load(f)
        s = score(space, folder)
        rows.append({"learner": name, "trial": k, "keys": doc["keys"], **(s or {"score": None})})
    return rows


def winners(rows):
    best = {}
    for r in rows:
        if r["score"] is not None and (r["learner"] not in best or r["score"] > best[r["learner"]]["score"]):
            best[r["learner"]] = r
    return best


def read_rows(study):
    path = os.path.join(study, "trials.jsonl")
    if not os.path.exists(path):
        fail(f"{path}: no scored trials (run --collect first)")
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def tuned_keys(space, learner, keys):
    """The keys of a trial that the learner's space draws or its fixed set names."""
    spec = space["learners"][learner]
    names = list(spec.get("set", {})) + list(spec.get("space", {}))
    return {k: keys[k] for k in names if k in keys}


def table(space, rows):
    """Markdown: per learner the trials scored and the best, median and worst scores, the
    best trial and its settings."""
    out = ["| learner | trials scored | best | median | worst | best trial: its settings |",
           "| --- | ---: | ---: | ---: | ---: | --- |"]
    for learner in space["learners"]:
        scores = sorted(r["score"] for r in rows if r["learner"] == learner and r["score"] is not None)
        if not scores:
            out.append(f"| {learner} | 0 | | | | |")
            continue
        best = max((r for r in rows if r["learner"] == learner and r["score"] is not None), key=lambda r: r["score"])
        med = scores[len(scores) // 2] if len(scores) % 2 else (scores[len(scores) // 2 - 1] + scores[len(scores) // 2]) / 2
        keys = ", ".join(f"`{k}={json.dumps(v)}`" for k, v in tuned_keys(space, learner, best["keys"]).items())
        out.append(f"| {learner} | {len(scores)} | {scores[-1]:.1f} | {med:.1f} | {scores[0]:.1f} | {best['trial']}: {keys} |")
    return "\n".join(out)


def winner_set(space, rows, learner):
    """The --set options of a learner's best trial (its space's keys and fixed set)."""
    best = winners(rows).get(learner)
    if best is None:
        fail(f"no scored trial of {learner}")
    return [f"{k}={json.dumps(v) if not isinstance(v, str) else v}" for k, v in tuned_keys(space, learner, best["keys"]).items()]


def trial_seconds(folder):
    """Wall seconds of a finished trial (its timing.json), or None."""
    try:
        with open(os.path.join(folder, "timing.json")) as f:
            t = json.load(f)
        return t["end"] - t["start"] if "end" in t else None
    except (OSError, ValueError, KeyError):
        return None


def status(trials):
    """done / running / todo and an ETA from each learner's finished trials."""
    done = running = failed = 0
    remaining = 0.0
    unknown = 0
    per = {}
    for name, _, folder in trials:
        if finished(folder):
            done += 1
            s = trial_seconds(folder)
            if s is not None:
                per.setdefault(name, []).append(s)
    for name, _, folder in trials:
        if finished(folder):
            continue
        try:
            with open(os.path.join(folder, "timing.json")) as f:
                timing = json.load(f)
            running += 0 if "end" in timing else 1
            failed += 1 if timing.get("exit", 0) != 0 else 0
        except (OSError, ValueError):
            pass
        if name in per:
            remaining += sum(per[name]) / len(per[name])
        else:
            unknown += 1
    at_once = max(1, running)
    if unknown and not per:
        eta = "ETA unknown until a first trial has finished"
    else:
        eta = f"ETA {remaining / at_once / 60:.0f} min at {at_once} at once" + (
            f", more: {unknown} trials of learners with none finished yet (a lower bound)" if unknown else "")
    waiting = len(trials) - done - running - failed
    failures = f", {failed} failed (their uabs.out or slurm/*.out say why; a rerun retries them)" if failed else ""
    return f"tune: {done} finished, {running} running, {waiting} waiting{failures}; {eta}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("space")
    ap.add_argument("--study", required=True)
    ap.add_argument("--trials", type=int)
    ap.add_argument("--seeds", default="100,101,102")
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--slurm", action="store_true", help="submit the unfinished trials as one job array")
    mode.add_argument("--local", action="store_true", help="run the unfinished trials here, one after another")
    mode.add_argument("--collect", action="store_true", help="score the finished trials, write trials.jsonl, winners.json")
    mode.add_argument("--status", action="store_true")
    mode.add_argument("--table", action="store_true", help="print the scored trials (trials.jsonl) as a Markdown table")
    mode.add_argument("--winner-set", metavar="LEARNER", help="print the --set options of LEARNER's best trial, one a line")
    ap.add_argument("--limit", type=int, help="run or submit at most this many unfinished trials")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "uabs"))
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    a = ap.parse_args(argv[:argv.index("--")] if "--" in argv else argv)
    a.sbatch = extra
    space = load_space(a.space)
    if a.table or a.winner_set:  # read-only: the study folder may be a copy (docs/results/tune/<space>)
        rows = read_rows(a.study)
        print(table(space, rows) if a.table else "\n".join(winner_set(space, rows, a.winner_set)))
        return
    trials_k = a.trials if a.trials is not None else space.get("trials", 24)
    if trials_k < 1:
        fail("--trials must be at least 1")
    try:
        seeds = [int(s) for s in a.seeds.split(",")]
    except ValueError:
        fail(f"--seeds {a.seeds}: comma-separated integers")
    os.makedirs(a.study, exist_ok=True)
    trials = prepare(space, a.study, trials_k, seeds)
    write_json(os.path.join(a.study, "study.json"), {"space": space, "trials_per_learner": trials_k, "seeds": seeds})
    todo = [t for t in trials if not finished(t[2])]
    if a.limit is not None:
        todo = todo[:a.limit]
    if a.status:
        print(status(trials))
        return
    if a.collect:
        rows = collect(space, trials)
        done = sum(r["score"] is not None for r in rows)
        print(f"tune: {done}/{len(rows)} trials finished")
        with open(os.path.join(a.study, "trials.jsonl.tmp"), "w") as f:
            for r in rows:
                f.write(json.dumps(r) + "\n")
        os.replace(os.path.join(a.study, "trials.jsonl.tmp"), os.path.join(a.study, "trials.jsonl"))
        best = winners(rows)
        write_json(os.path.join(a.study, "winners.json"), best)
        for name, r in best.items():
            print(f"  {name}: trial {r['trial']} score {r['score']:.1f}  {json.dumps(r['keys'])}")
        return
    if not os.access(a.bin, os.X_OK):
        fail(f"{a.bin} is not an executable (build it, or pass --bin)")
    if not todo:
        print("tune: every trial is finished; --collect scores them")
        return
    if a.slurm:
        submit_slurm(a.bin, a.study, todo, a.sbatch)
    else:
        run_local(a.bin, todo, lambda m: print("tune: " + m, flush=True))


if __name__ == "__main__":
    main()
