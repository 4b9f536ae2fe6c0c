#!/usr/bin/env python3
"""`uabs live` with a fleet: the learner's seconds per window against U (see fleet_live_bench.sh).

For one scenario and preset: U = 1, 2, 4 UABS (`--set fleet.size=U`), the preset's T, N,
deployed method and shadows (every method), live.synchronous = true, WINDOWS windows, run
seed 1; every U a separate process with its own state folder, ROUNDS times round-robin.
From tasks.jsonl: learner_s (replaying every method's flight on the window, adapting every
learner for N episodes, the checkpoint) and each learner's methods[m].learned.seconds.
Window 0 is counted apart (its first learning pays one-off costs: the stores' and the
networks' first use) and the medians are over windows >= 1 of every round. The goal
(issue 21): learning a window takes at most a tenth of its real-time length, learner_s <=
T x step / 10 at U = 4 with every shadow method; "holds" is judged on the largest counted
window.
"""
import os
import sys

import live_runs as lr

PROG = "fleet_live_bench"
uabs, cfg, preset, windows, rounds, out, commit = (sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]),
                                                   int(sys.argv[5]), sys.argv[6], sys.argv[7])
SEED = 1
FLEETS = (1, 2, 4)
GOAL = 0.1  # learner_s <= T x step / 10


def one(u, r):
    state = os.path.join(out, f"u{u}.{r}")
    cmd = [uabs, "live", preset, "--state", state, "--sumocfg", cfg, "--windows", str(windows), "--seed", str(SEED),
           "--set", f"fleet.size={u}", "--set", "live.synchronous=true"]
    print(f"{PROG}: {preset}: round {r + 1} of {rounds}: U = {u}", file=sys.stderr, flush=True)
    lr.run(PROG, cmd, state + ".console")
    return lr.read_state(PROG, state)


load = lr.LoadSampler().start()
runs = {u: [] for u in FLEETS}
for r in range(rounds):
    for u in FLEETS:
        runs[u].append(one(u, r))
load.stop()

config = runs[FLEETS[0]][0]["config"]
live = config["live"]
T = live["window_steps"]
N = live["episodes"] or config["experiment"]["episodes"]
step_s = config["scenario"]["sumo"]["traffic"]["sumo"]["step_length_s"]
budget = GOAL * T * step_s
learners = [m for m in [live["deployed"]] + live["shadows"]
            if "learned" in runs[FLEETS[0]][0]["tasks"][-1]["methods"].get(m, {})]


def summary(u):
    counted = [t for run in runs[u] for t in run["tasks"] if t["window"] >= 1]
    first = [t["learner_s"] for run in runs[u] for t in run["tasks"] if t["window"] == 0]
    if not counted:
        lr.fail(PROG, f"U = {u}: no window >= 1 learned (raise WINDOWS)")
    ls = [t["learner_s"] for t in counted]
    per = {m: lr.median([t["methods"][m]["learned"]["seconds"] for t in counted]) for m in learners}
    users = lr.median([w["ground_users"]["mean"] for run in runs[u] for w in run["windows"]])
    return {"n": len(ls), "med": lr.median(ls), "max": max(ls), "first": lr.median(first), "per": per, "users": users}


S = {u: summary(u) for u in FLEETS}
fleet = config.get("fleet", {})
print(f"`uabs live {preset}` with U UABS: {cfg}; T = {T} steps of {step_s:g} s, N = {N} episodes, deployed "
      f"{live['deployed']}, shadows {', '.join(live['shadows'])}; fleet.learning {fleet.get('learning')} (U = 1: the "
      f"one-UABS path); live.synchronous = true, {windows} windows, run seed {SEED}, {rounds} round(s), round-robin")
print(f"goal: learner s per window <= T x {step_s:g} s / 10 = {budget:g} s (a tenth of the window's real-time length)")
print(f"machine: {lr.machine(commit, load)}")
print()
print(f"| U | ground users / step | windows counted (>= 1) | window 0 learner s | learner s / window, median | max | "
      f"{' | '.join(m + ' s' for m in learners)} | replay + checkpoint s | median / (T/10) | max / (T/10) | holds | "
      f"x U = 1 |")
print("| ---: | ---: | ---: | ---: | ---: | ---: | " + " | ".join("---:" for _ in learners) + " | ---: | ---: | ---: | --- | ---: |")
for u in FLEETS:
    s = S[u]
    rest = s["med"] - sum(s["per"].values())
    per = " | ".join(f"{s['per'][m]:.2f}" for m in learners)
    print(f"| {u} | {s['users']:.1f} | {s['n']} | {s['first']:.2f} | {s['med']:.2f} | {s['max']:.2f} | {per} | {rest:.2f} | "
          f"{s['med'] / budget:.2f} | {s['max'] / budget:.2f} | {'yes' if s['max'] <= budget else 'NO'} | "
          f"{s['med'] / S[FLEETS[0]]['med']:.2f} |")
