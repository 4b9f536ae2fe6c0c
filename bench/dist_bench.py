#!/usr/bin/env python3
"""`uabs live` over K ranks: the exchange's cost per window against K (see dist_bench.sh).

Every run is a separate process (mpirun's ranks: one job) with its own state folder, the
same preset, scenario, run seed (rank r: seed + r), WINDOWS x T steps, N episodes and
live.synchronous = true; the kinds run round-robin ROUNDS times so that a change of load
on a shared machine hits them alike. Read back from every rank's state folder:
  tasks.jsonl    learner_s (the learner's wall time for the window, the exchange included)
                 and its "exchange" record: bytes_sent, seconds (the exchange call's wall
                 time: the gather, the wait for the slowest rank to reach it, the average;
                 its min over the windows is the nearest to the gather alone)
  run.jsonl      the end line's loop_s (the live loop after SUMO's start and warm-up; with
                 synchronous learners it holds every window's flight, learning and exchange)
Pooled over ranks, windows and rounds: medians (and the exchange's max); the exchange's
share is its seconds summed over the learner seconds summed (the same lines). The wall per
window is loop_s / windows per rank, the slowest rank per run, the median over the rounds;
its ratio is to K = 1 on the same backend (mpirun's ranks: embedded libsumo, like plain
`uabs live`; --ranks K: TraCI, which the serial mode implies).
"""
import os
import sys

import live_runs as lr

PROG = "dist_bench"
uabs, cfg, windows, T, N, rounds, out, commit = (sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]),
                                                 int(sys.argv[5]), int(sys.argv[6]), sys.argv[7], sys.argv[8])
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PRESET = "urban"
SEED = 1
MPI_OPTS = (["--allow-run-as-root"] if os.geteuid() == 0 else []) + ["--oversubscribe", "--bind-to", "none"]
SETS = [f"live.window_steps={T}", f"live.episodes={N}", "live.synchronous=true"]

# (key, K, mode, backend, the command's head before `live`, extra options)
KINDS = [("k1", 1, "plain `uabs live`", "embedded", [], []),
         ("k1_traci", 1, "plain `uabs live --backend traci`", "traci", [], ["--backend", "traci"])]
for k in (2, 4):
    KINDS.append((f"mpi{k}", k, f"`mpirun -np {k}`", "embedded", ["mpirun"] + MPI_OPTS + ["-np", str(k)], []))
    KINDS.append((f"serial{k}", k, f"`--ranks {k}` (serial)", "traci", [], ["--ranks", str(k)]))


def one(key, k, head, extra, r):
    state = os.path.join(out, f"{key}.{r}")
    cmd = head + [uabs, "live", PRESET, "--state", state, "--sumocfg", cfg, "--windows", str(windows),
                  "--seed", str(SEED)] + extra
    for s in SETS:
        cmd += ["--set", s]
    print(f"{PROG}: round {r + 1} of {rounds}: {key}", file=sys.stderr, flush=True)
    lr.run(PROG, cmd, state + ".console")
    folders = [state] if k == 1 else [os.path.join(state, f"rank_{i}") for i in range(k)]
    return [lr.read_state(PROG, f) for f in folders]


load = lr.LoadSampler().start()
runs = {key: [] for key, *_ in KINDS}
for r in range(rounds):
    for key, k, _, _, head, extra in KINDS:
        runs[key].append(one(key, k, head, extra, r))
load.stop()


def summary(key, k):
    tasks = [t for ranks in runs[key] for rank in ranks for t in rank["tasks"]]
    ex = [t["exchange"] for t in tasks if "exchange" in t]
    if k > 1 and len(ex) != len(tasks):
        lr.fail(PROG, f"{key}: {len(tasks) - len(ex)} learned window(s) without an exchange record")
    walls = [max(rank["end"]["loop_s"] / rank["end"]["windows_flown"] for rank in ranks) for ranks in runs[key]]
    s = {"lines": len(tasks), "learner": lr.median([t["learner_s"] for t in tasks]), "wall": lr.median(walls),
         "rounds_gt1": sum(1 for e in ex if e["rounds"] > 1), "alone": sum(1 for e in ex if len(e["ranks"]) < k)}
    if ex:
        secs = [e["seconds"] for e in ex]
        s.update(bytes=lr.median([e["bytes_sent"] for e in ex]), ex_med=lr.median(secs), ex_min=min(secs), ex_max=max(secs),
                 share=sum(secs) / sum(t["learner_s"] for t in tasks if "exchange" in t))
    return s


S = {key: summary(key, k) for key, k, *_ in KINDS}
cfgj = runs["k1"][0][0]["config"]
live = cfgj["live"]
print(f"`uabs live {PRESET}` over K ranks: {os.path.relpath(cfg, ROOT)}, "
      f"{windows} windows x T = {T} steps, N = {N} episodes, live.synchronous = true, methods {live['deployed']} + "
      f"{', '.join(live['shadows'])} (the shared theta^0: comps, transfer), run seed {SEED} (rank r: {SEED} + r), "
      f"{rounds} round(s) of each kind, round-robin; mpirun {' '.join(MPI_OPTS)}")
print(f"machine: {lr.machine(commit, load)}")
print()
print("| K | mode | backend | learned windows (ranks x windows x rounds) | bytes sent / rank / window | exchange s / window, "
      "median | exchange s, min / max | learner s / window, median | exchange / learner | wall s / window | x K = 1 (same backend) |")
print("| ---: | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
base = {"embedded": S["k1"]["wall"], "traci": S["k1_traci"]["wall"]}
for key, k, mode, backend, _, _ in KINDS:
    s = S[key]
    if "bytes" in s:
        ex = [f"{s['bytes']:,.0f}", f"{s['ex_med']:.4f}", f"{s['ex_min']:.4f} / {s['ex_max']:.3f}"]
        share = f"{100 * s['share']:.1f} %"
    else:
        ex, share = ["0 (no exchange)", "-", "-"], "-"
    print(f"| {k} | {mode} | {backend} | {s['lines']} | {' | '.join(ex)} | {s['learner']:.3f} | {share} | "
          f"{s['wall']:.3f} | {s['wall'] / base[backend]:.2f} |")
odd = [f"{key}: {s['rounds_gt1']} exchange(s) of more than one round, {s['alone']} without every rank"
       for key, s in S.items() if s["rounds_gt1"] or s["alone"]]
if odd:
    print()
    print("note: " + "; ".join(odd))
if os.cpu_count() and os.cpu_count() < 4:
    print()
    print(f"note: {os.cpu_count()} cores: K = 4 runs 4 simulations and 4 learners on {os.cpu_count()} cores "
          f"(oversubscribed), so its exchange waits for the slowest rank's share of the cores.")
