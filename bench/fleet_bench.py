#!/usr/bin/env python3
"""The fleet loop's cost against U, from one run (see fleet_bench.sh).

Every measurement is a separate process, run round-robin (one of each kind, then the next
round) so that a change of load on a shared machine hits all kinds alike; each number is
the median over the rounds, of wall time and of CPU time (user + system). The ratios are
to the plain `sumo` binary on the same arguments (process start to end), measured in the
same rounds. Inside each fleet run the driver also times the episode's steps (the loop)
and, within them, SUMO's step() calls: "loop / SUMO" is the loop's CPU time over SUMO's
stepping in that same process and moment (what the fleet adds to the stepping, immune to
the machine's load changing between runs), "world ms/step" the loop's CPU time less
SUMO's, per step: the world step, the state encoder and the policy of U UABS. Both are
medians over the rounds of the per-run values.
"""
import os
import resource
import statistics
import subprocess
import sys
import time

build, cfg, steps, rounds, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
driver = os.path.join(build, "bench", "bench_fleet_step")
users = {"g30": ["--penetration", "0", "--ground-users", "30"], "all": ["--penetration", "1"]}
users_label = {"g30": "30 synthetic GUEs among the traffic", "all": "every vehicle a GUE (penetration 1)"}


def sumo_args(extra):
    return subprocess.run([driver, "--sumocfg", cfg, "--out", out, "--print-args", *extra], check=True,
                          capture_output=True).stdout.decode().split("\0")[:-1]


def sumo_binary(extra):
    args = sumo_args(extra)  # writes the synthetic routes the fleet runs read too

    def run():
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(["sumo"] + args + ["--end", str(steps)], check=True, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        t1 = time.perf_counter()
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        return t1 - t0, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime), "", "", None, None
    return run


def fleet(u, policy, extra):
    def run():
        line = subprocess.run([driver, "--sumocfg", cfg, "--out", out, "--steps", str(steps), "--uabs", str(u),
                               "--policy", policy, *extra], check=True, capture_output=True).stdout.decode().split()
        loop_cpu, sumo_cpu = float(line[7]), float(line[9])
        ratio = loop_cpu / sumo_cpu if sumo_cpu > 0 else float("nan")
        return float(line[2]), float(line[3]), line[4], line[5] if u > 0 else "", ratio, (loop_cpu - sumo_cpu) / steps
    return run


kinds = []  # (key, users, label, run)
for g in ("g30", "all"):
    kinds.append((f"{g}_sumo", g, "plain `sumo` binary, same options", sumo_binary(users[g])))
    kinds.append((f"{g}_u0", g, "libsumo stepping alone (U = 0)", fleet(0, "random", users[g])))
    policies = ("random", "greedy") if g == "g30" else ("random",)
    for policy in policies:
        for u in (1, 2, 4, 8):
            kinds.append((f"{g}_{policy}_u{u}", g, f"U = {u}, {policy}", fleet(u, policy, users[g])))

wall, cpu, count, packets, ratio, world = {}, {}, {}, {}, {}, {}
for r in range(rounds):
    print(f"fleet_bench: {os.path.basename(cfg)}: round {r + 1} of {rounds}", file=sys.stderr, flush=True)
    for key, _, _, run in kinds:
        w, c, n, p, q, m = run()
        wall.setdefault(key, []).append(w)
        ratio.setdefault(key, []).append(q)
        world.setdefault(key, []).append(m)
        cpu.setdefault(key, []).append(c)
        count[key], packets[key] = n, p

W = {k: statistics.median(v) for k, v in wall.items()}
C = {k: statistics.median(v) for k, v in cpu.items()}


def fmt(x):
    return f"{x:.3f}" if x >= 0.01 else f"{x:.2g}"


cpu_model = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
version = subprocess.run(["sumo", "--version"], capture_output=True).stdout.decode().splitlines()[0]
print(f"machine: {os.cpu_count()} cores ({cpu_model}); load average before: {os.getloadavg()[0]:.2f}; {version}; "
      f"{time.strftime('%Y-%m-%d', time.gmtime())}")
print(f"scenario: {cfg}; {steps} steps of 1 s; SUMO start + episode + close; urban task (1500 m x 900 m centred, "
      f"UABS at 100 m); median of {rounds} rounds")
print()
print("| ground users | run | wall s | CPU s | GUE-steps | fleet packets | wall / sumo | CPU / sumo | loop / SUMO | "
      "world ms/step |")
print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
for key, g, label, _ in kinds:
    base = f"{g}_sumo"
    in_process = ["", ""]
    if ratio[key][0] is not None:
        in_process = [fmt(statistics.median(ratio[key])), f"{1000.0 * statistics.median(world[key]):.3f}"]
    print(f"| {users_label[g]} | {label} | {W[key]:.4f} | {C[key]:.3f} | {count[key]} | {packets[key]} | "
          f"{fmt(W[key] / W[base])} | {fmt(C[key] / C[base]) if C[base] > 0 else ''} | {in_process[0]} | "
          f"{in_process[1]} |")
