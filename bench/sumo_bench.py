#!/usr/bin/env python3
"""Episode-time ratios of the SUMO traffic sources, from one run (see sumo_bench.sh).

Every measurement is a separate process, run round-robin (one of each kind, then the next
round) so that a change of load on a shared machine hits all kinds alike; each number is
the median over the rounds, of wall time and of CPU time (user + system, the sumo server
included).
"""
import os
import resource
import statistics
import subprocess
import sys
import time

root, build, cfg, steps, rounds = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])
out = sys.argv[6]
driver = os.path.join(build, "bench", "bench_sumo_episode")
here = os.path.dirname(os.path.abspath(__file__))

args = subprocess.run([driver, "--sumocfg", cfg, "--out", out, "--print-args"], check=True,
                      capture_output=True).stdout.decode().split("\0")[:-1]


def sumo_binary():
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(["sumo"] + args + ["--end", str(steps)], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    t1 = time.perf_counter()
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return t1 - t0, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime), ""


def cxx(name, extra=()):
    def run():
        line = subprocess.run([driver, "--sumocfg", cfg, "--out", out, "--steps", str(steps), "--only", name, *extra],
                              check=True, capture_output=True).stdout.decode().split()
        return float(line[1]), float(line[2]), line[3]
    return run


def python(mode, loop_only=False):
    def run():
        line = subprocess.run([sys.executable, os.path.join(here, "sumo_python_traci.py"), mode, str(steps), "--", *args],
                              check=True, capture_output=True).stdout.decode().strip().splitlines()[-1].split()
        return (float(line[4]) if loop_only else float(line[1])), (float("nan") if loop_only else float(line[2])), line[3]
    return run


g30 = ["--penetration", "0", "--ground-users", "30"]
kinds = [
    ("sumo_binary", "plain `sumo` binary, same options (process start to end)", sumo_binary),
    ("embedded_cold", "libsumo: start + episode + close", cxx("embedded_cold")),
    ("embedded_warm", "libsumo: reset by load + episode", cxx("embedded_warm")),
    ("traci_cold", "TraCI (sumo server): launch + episode + close", cxx("traci_cold")),
    ("traci_warm", "TraCI: reset by load + episode", cxx("traci_warm")),
    ("record", "replay mode, first episode (runs libsumo, records)", cxx("record")),
    ("replay", "replay mode, a later episode", cxx("replay")),
    ("python_getters", "Python traci, per-vehicle getters: traci.start + episode + close", python("getters")),
    ("python_subscriptions", "Python traci, subscriptions: traci.start + episode + close", python("subscriptions")),
    ("g30_embedded_warm", "30 GUEs among the traffic: libsumo, reset by load + episode", cxx("embedded_warm", g30)),
    ("g30_traci_warm", "30 GUEs among the traffic: TraCI, reset by load + episode", cxx("traci_warm", g30)),
    ("g30_replay", "30 GUEs among the traffic: replay, a later episode", cxx("replay", g30)),
]
loop_kinds = [
    ("python_getters_loop", "Python traci, per-vehicle getters: the steps only", python("getters", True)),
    ("python_subscriptions_loop", "Python traci, subscriptions: the steps only", python("subscriptions", True)),
]

wall, cpu, count = {}, {}, {}
for r in range(rounds):
    print(f"sumo_bench: round {r + 1} of {rounds}", file=sys.stderr, flush=True)
    for key, _, run in kinds:
        w, c, n = run()
        wall.setdefault(key, []).append(w)
        cpu.setdefault(key, []).append(c)
        count[key] = n
# The steps-only Python numbers come from the same runs' output; one more run each is enough.
for key, _, run in loop_kinds:
    w, c, n = run()
    wall[key] = [w]
    cpu[key] = [float("nan")]
    count[key] = n

W = {k: statistics.median(v) for k, v in wall.items()}
C = {k: statistics.median(v) for k, v in cpu.items()}

cpu_model = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
version = subprocess.run(["sumo", "--version"], capture_output=True).stdout.decode().splitlines()[0]
print(f"machine: {os.cpu_count()} cores ({cpu_model}); load average before: {os.getloadavg()[0]:.2f}; {version}; "
      f"{time.strftime('%Y-%m-%d', time.gmtime())}")
print(f"scenario: {cfg}; {steps} steps of 1 s; every vehicle's position read each step (penetration 1) unless "
      f"said; median of {rounds} rounds")
print()
print("| run | wall s | CPU s | vehicle-steps |")
print("| --- | ---: | ---: | ---: |")
for key, label, _ in kinds + loop_kinds:
    c = "" if C[key] != C[key] else f"{C[key]:.3f}"
    w = f"{W[key]:.4f}" if W[key] >= 0.001 else f"{W[key]:.2g}"
    print(f"| {label} | {w} | {c} | {count[key]} |")
print()
print("| ratio | wall | CPU |")
print("| --- | ---: | ---: |")


def fmt(x):
    return f"{x:.3f}" if x >= 0.01 else f"{x:.2g}"


def row(label, a, b, with_cpu=True):
    c = fmt(C[a] / C[b]) if with_cpu and C[b] > 0 else ""
    print(f"| {label} | {fmt(W[a] / W[b])} | {c} |")


row("libsumo (start + episode + close) / plain sumo binary", "embedded_cold", "sumo_binary")
row("TraCI / libsumo (cold)", "traci_cold", "embedded_cold")
row("TraCI / libsumo (warm)", "traci_warm", "embedded_warm")
row("replay / live libsumo (warm)", "replay", "embedded_warm", with_cpu=False)
row("Python traci getters / libsumo (cold, starts included)", "python_getters", "embedded_cold")
row("Python traci subscriptions / libsumo (cold, starts included)", "python_subscriptions", "embedded_cold")
row("Python traci getters, steps only / libsumo (warm)", "python_getters_loop", "embedded_warm", with_cpu=False)
row("Python traci subscriptions, steps only / libsumo (warm)", "python_subscriptions_loop", "embedded_warm", with_cpu=False)
row("30 GUEs: TraCI / libsumo (warm)", "g30_traci_warm", "g30_embedded_warm")
row("30 GUEs: replay / libsumo (warm)", "g30_replay", "g30_embedded_warm", with_cpu=False)
