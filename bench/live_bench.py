#!/usr/bin/env python3
"""`uabs live` against its goals, from one run (see live_bench.sh).

Each kind below runs LIVE_BENCH_UABS_ROUNDS (1) times, round-robin. Every uabs run is a
separate process with its own state folder, at full penetration (live.penetration_rate = 1),
the same run seed (hence the same SUMO seed) and the same WINDOWS x T span:
  embedded_learner  libsumo, default methods and N, the learner asynchronous (the real thing)
  traci_learner     the same over TraCI (a sumo server)
  embedded_minimal  libsumo, no shadows, live.episodes = 1: the live loop's own overhead
The plain `sumo` binary then runs the very same simulation (the arguments, begin time,
warm-up and seed read from embedded_learner's run.jsonl start line; its output options
sent to a temporary folder), together with a run that stops at the end of the warm-up:
LIVE_BENCH_ROUNDS (1) such pairs after every uabs run, so that load changes hit both sides.
The medians' difference is the stepping part, comparable to the live loop's wall time
(which starts after SUMO's start and warm-up).
"""
import json
import os
import resource
import statistics
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

uabs, cfg, windows, T, out, preset = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5], sys.argv[6]
ROUNDS = int(os.environ.get("LIVE_BENCH_ROUNDS", "1"))            # plain sumo pairs after each uabs run
UABS_ROUNDS = int(os.environ.get("LIVE_BENCH_UABS_ROUNDS", "1"))  # each uabs kind: not cheap
SEED = 1
GOAL_LEARNER = 1.0 / 20.0  # learner seconds per window <= T/20
GOAL_OVERHEAD = 1.15       # live loop wall <= 1.15 x plain sumo's stepping wall


def fail(msg):
    print(f"live_bench: {msg}", file=sys.stderr)
    sys.exit(1)


def jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def run_uabs(name, backend, sets, round_):
    state = os.path.join(out, f"{name}.{round_}")
    cmd = [uabs, "live"] + ([preset] if preset else []) + [
        "--state", state, "--sumocfg", cfg, "--backend", backend, "--windows", str(windows), "--seed", str(SEED),
        "--set", f"live.window_steps={T}", "--set", "live.penetration_rate=1"]
    for s in sets:
        cmd += ["--set", s]
    print(f"live_bench: {name} ({' '.join(sets) or 'defaults'}), round {round_ + 1} of {UABS_ROUNDS}", file=sys.stderr,
          flush=True)
    logs = os.path.join(state, "live")
    console_path = state + ".console"
    console = open(console_path, "wb")
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=console, stderr=subprocess.STDOUT)
    p.wait()
    process_s = time.perf_counter() - t0
    console.close()
    if p.returncode != 0:
        with open(console_path, "rb") as f:
            sys.stderr.write(f.read().decode(errors="replace")[-3000:])
        fail(f"{name}: uabs live exited with {p.returncode}: {' '.join(cmd)}")
    run = jsonl(os.path.join(logs, "run.jsonl"))
    start = next((r for r in run if r.get("event") == "start"), None)
    end = next((r for r in run if r.get("event") == "end"), None)
    if start is None or end is None or "sumo" not in start:
        fail(f"{name}: run.jsonl has no start or end line")
    loop_s = end.get("loop_s")  # the live loop's own clock: after SUMO's start and warm-up, before the learner drains
    if loop_s is None:
        fail(f"{name}: the end line of run.jsonl has no loop_s")
    if end.get("cause") != "windows":
        fail(f"{name}: the run ended by {end.get('cause')}: {end.get('message')}")
    with open(os.path.join(state, "live.json")) as f:
        config = json.load(f)["config"]
    tasks_path = os.path.join(logs, "tasks.jsonl")
    return {"name": name, "state": state, "start": start, "end": end, "config": config, "process_s": process_s, "loop_s": loop_s,
            "windows": jsonl(os.path.join(logs, "windows.jsonl")),
            "tasks": jsonl(tasks_path) if os.path.exists(tasks_path) else []}


def output_options(path):
    """The cfg's options that write files (so that plain sumo is sent elsewhere)."""
    names = []
    for el in ET.parse(path).getroot().iter():
        tag = el.tag.split("}")[-1]
        if el.get("value") is None:
            continue
        if tag.endswith("-output") or tag in ("log", "message-log", "error-log", "log-file") or tag.startswith("save-state") \
                or tag == "output-prefix":
            names.append(tag)
    return names


def plain_sumo_args(start, state, scratch):
    args = list(start["sumo"]["arguments"])
    args = [a.replace(state, scratch) if isinstance(a, str) else a for a in args]
    # drop any --begin/--end: we set them
    clean, i = [], 0
    while i < len(args):
        if args[i] in ("--begin", "-b", "--end", "-e"):
            i += 2
            continue
        clean.append(args[i])
        i += 1
    given = {a.lstrip("-") for a in clean if a.startswith("--")}
    for opt in output_options(cfg):
        if opt in given:
            continue
        if opt == "save-state.prefix" or opt.startswith("save-state"):
            if opt == "save-state.prefix":
                clean += ["--save-state.prefix", os.path.join(scratch, "state")]
            continue
        clean += ["--" + opt, os.path.join(scratch, opt + ".out")]
    for a in clean:  # the folders of the redirected outputs
        if isinstance(a, str) and a.startswith(scratch):
            os.makedirs(os.path.dirname(a), exist_ok=True)
    return clean


def timed(cmd):
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    t1 = time.perf_counter()
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        sys.stderr.write(p.stderr.decode(errors="replace")[-3000:])
        fail(f"plain sumo exited with {p.returncode}: {' '.join(cmd)}")
    return t1 - t0, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def fmt(x, d=3):
    return "n/a" if x is None else f"{x:.{d}f}"


def verdict(ok):
    return "met" if ok else "MISSED"


load_before = os.getloadavg()
t_begin = time.time()

KINDS = [("embedded_learner", "embedded", ["live.synchronous=false"]),
         ("traci_learner", "traci", ["live.synchronous=false"]),
         ("embedded_minimal", "embedded", ["live.synchronous=false", "live.shadows=[]", "live.episodes=1"])]
def g(v):
    return f"{v:g}"


full_w, full_c, start_w, start_c = [], [], [], []
plain = {}


def plain_sumo_pairs(first):
    """ROUNDS pairs of plain sumo runs (startup only, then the whole span), the same simulation as
    `first`'s; run after every uabs run, so that a change of load hits both sides alike."""
    if not plain:
        info = first["start"]["sumo"]
        plain["seed"] = info["seed"]
        plain["warmup"] = float(info["warmup_s"])
        plain["live_begin"] = float(info["begin_s"])
        plain["span"] = float(first["end"]["simulated_s"])
        plain["begin"] = plain["live_begin"] - plain["warmup"]
        scratch = os.path.join(out, "plain_sumo")
        os.makedirs(scratch, exist_ok=True)
        base = plain_sumo_args(first["start"], first["state"], scratch)
        if "--seed" not in base:
            base += ["--seed", str(plain["seed"])]
        plain["full"] = ["sumo"] + base + ["--begin", g(plain["begin"]), "--end", g(plain["live_begin"] + plain["span"])]
        plain["startup"] = ["sumo"] + base + ["--begin", g(plain["begin"]), "--end", g(plain["live_begin"])]
    for _ in range(ROUNDS):
        print(f"live_bench: plain sumo, pair {len(full_w) + 1}", file=sys.stderr, flush=True)
        w, c = timed(plain["startup"])
        start_w.append(w)
        start_c.append(c)
        w, c = timed(plain["full"])
        full_w.append(w)
        full_c.append(c)


rounds_of = {}
for i in range(UABS_ROUNDS):  # round-robin, so that a change of load hits every kind alike
    for name, backend, sets in KINDS:
        r = run_uabs(name, backend, sets, i)
        rounds_of.setdefault(name, []).append(r)
        plain_sumo_pairs(rounds_of[KINDS[0][0]][0])

every = [r for rs in rounds_of.values() for r in rs]
seeds = {r["state"]: r["start"]["sumo"]["seed"] for r in every}
if len(set(seeds.values())) != 1:
    fail(f"the runs got different SUMO seeds: {seeds}")
spans = {r["state"]: r["end"]["simulated_s"] for r in every}
if len(set(spans.values())) != 1:
    fail(f"the runs simulated different spans: {spans}")


def merged(rs):
    """One kind's rounds as one run: medians of the wall times and latencies, learner_s pooled."""
    m = dict(rs[0])
    med = statistics.median
    m["end"] = dict(rs[0]["end"])
    m["end"]["wall_s"] = med(r["end"]["wall_s"] for r in rs)
    m["end"]["step_latency_ms"] = {k: med(r["end"]["step_latency_ms"][k] for r in rs) for k in ("median", "p99", "max")}
    m["end"]["windows_skipped"] = sum(r["end"].get("windows_skipped", 0) for r in rs)
    loops = [r["loop_s"] for r in rs if r["loop_s"] is not None]
    m["loop_s"] = med(loops) if loops else None
    m["process_s"] = med(r["process_s"] for r in rs)
    m["windows"] = [{"wall_s": med(sum(w["wall_s"] for w in r["windows"]) for r in rs)}]
    m["tasks"] = [t for r in rs for t in r["tasks"]]
    return m


learner, traci, minimal = (merged(rounds_of[name]) for name, _, _ in KINDS)
runs = [learner, traci, minimal]
sumo_seed, warmup, live_begin = plain["seed"], plain["warmup"], plain["live_begin"]
span, sumo_begin = plain["span"], plain["begin"]
sumo_full = statistics.median(full_w)
sumo_start = statistics.median(start_w)
sumo_step = sumo_full - sumo_start
sumo_step_cpu = statistics.median(full_c) - statistics.median(start_c)

load_after = os.getloadavg()
try:
    sumo_version = subprocess.run(["sumo", "--version"], capture_output=True).stdout.decode().splitlines()[0]
except Exception:  # noqa: BLE001
    sumo_version = "?"
cpu_model = "?"
try:
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                cpu_model = line.split(":", 1)[1].strip()
                break
except OSError:
    pass

# ---- report ----
cfgj = learner["config"]
live_cfg = cfgj.get("live", {})
N = live_cfg.get("episodes", 0) or cfgj.get("experiment", {}).get("episodes")
deployed = live_cfg.get("deployed")
shadows = live_cfg.get("shadows", [])
step_s = span / (windows * T) if windows * T else 1.0
T_s = T * step_s

print(f"uabs live benchmark: {cfg}")
print(f"  {windows} windows x T = {T} steps ({g(T_s)} s simulated each), full penetration, run seed {SEED}, "
      f"SUMO seed {sumo_seed}, warm-up {g(warmup)} s (SUMO begins at {g(sumo_begin)} s, the live loop at {g(live_begin)} s)")
print(f"  {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime(t_begin))}; uabs runs: {UABS_ROUNDS} round(s) of each kind"
      f"{' (medians; learner_s pooled)' if UABS_ROUNDS > 1 else ''}; plain sumo: medians of {len(full_w)} pairs,"
      f" {ROUNDS} after each uabs run")
print(f"  machine: nproc {os.cpu_count()}, {cpu_model}; load average {' '.join(f'{x:.2f}' for x in load_before)} "
      f"before, {' '.join(f'{x:.2f}' for x in load_after)} after ({time.time() - t_begin:.0f} s); {sumo_version}")
print(f"  uabs: {uabs} (preset {cfgj.get('name')}); ground users per step, mean {fmt(learner['end']['ground_users']['mean'], 1)}")
print()

print("1. live-loop latency per step (run.jsonl end line, every step of the run; ms)")
print(f"   {'run':<18} {'median':>8} {'p99':>8} {'max':>8}")
for r in runs:
    lat = r["end"]["step_latency_ms"]
    print(f"   {r['name']:<18} {fmt(lat['median']):>8} {fmt(lat['p99']):>8} {fmt(lat['max']):>8}")
le, lt = learner["end"]["step_latency_ms"], traci["end"]["step_latency_ms"]
if le["median"]:
    print(f"   TraCI / embedded: median {lt['median'] / le['median']:.2f}x, p99 {lt['p99'] / le['p99']:.2f}x "
          f"(no goal stated; for scale, real time allows {1000 * step_s:g} ms a step)")
print()

print(f"2. the learner's seconds per window (tasks.jsonl learner_s), methods {deployed} + shadows "
      f"{','.join(shadows) or 'none'}, N = {N} episodes; goal <= T/20 = {T_s * GOAL_LEARNER:g} s")
print(f"   {'run':<18} {'windows':>7} {'median s':>9} {'max s':>8} {'median/T':>9} {'max/T':>8}  goal")
for r in (learner, traci, minimal):
    ls = [t["learner_s"] for t in r["tasks"] if "learner_s" in t]
    if not ls:
        print(f"   {r['name']:<18} {0:>7}  (no window learned)")
        continue
    med, mx = statistics.median(ls), max(ls)
    tag = verdict(mx <= T_s * GOAL_LEARNER)
    if r is minimal:
        tag = "(not the goal's set-up: no shadows, N = 1)"
    print(f"   {r['name']:<18} {len(ls):>7} {med:>9.3f} {mx:>8.3f} {med / T_s:>9.4f} {mx / T_s:>8.4f}  {tag}")
    skipped = r["end"].get("windows_skipped", 0)
    if skipped:
        print(f"   {'':<18} {skipped} window(s) skipped: the learner fell behind (live.max_backlog)")
print()

print("3. unpaced real-time factor (simulated s / wall s) and the overhead against plain sumo")
print(f"   plain sumo, same arguments, seed {sumo_seed}, --begin {g(sumo_begin)} --end {g(live_begin + span)}; "
      f"medians of {len(full_w)} runs each:")
print(f"     whole process (start + {g(warmup)} s warm-up + {g(span)} s)  {sumo_full:8.3f} s wall")
print(f"     startup: the same, --end {g(live_begin)} (start + warm-up)    {sumo_start:8.3f} s wall")
print(f"     stepping part = difference ({g(span)} s simulated)              {sumo_step:8.3f} s wall, "
      f"{sumo_step_cpu:.3f} s CPU; real-time factor {span / sumo_step if sumo_step > 0 else float('nan'):.1f}")
print("   uabs, three wall times of the same run (none includes SUMO's start and warm-up):")
print("     loop s    = the end line's loop_s: the live loop from after SUMO's start and warm-up to its last window")
print("                 (all windows stepped, recorded and saved; the learner's drain after it excluded: the figure for the goal)")
print("     end s     = the end line's wall_s: the loop plus closing SUMO and draining the learner's queue")
print("                 (every window still queued or being learned when the loop stops)")
print("     windows s = windows.jsonl wall_s summed: the steps alone, without the saving between windows")
print(f"   {'run':<18} {'loop s':>8} {'RTF':>7} {'x sumo':>7}  {'goal<=' + format(GOAL_OVERHEAD, 'g') + 'x':<12} "
      f"{'end s':>8} {'x sumo':>7} {'windows s':>9} {'x sumo':>7} {'process s':>9}")
for r in (learner, minimal, traci):
    wall = r["end"]["wall_s"]
    loop = r["loop_s"]
    wsum = sum(w["wall_s"] for w in r["windows"])

    def x(v):
        return v / sumo_step if sumo_step > 0 and v is not None else float("nan")
    rtf = span / loop if loop else float("nan")
    tag = verdict(x(loop) <= GOAL_OVERHEAD) if r is not traci else "(TraCI)"
    print(f"   {r['name']:<18} {fmt(loop):>8} {rtf:>7.1f} {x(loop):>7.2f}  {tag:<12} {wall:>8.3f} {x(wall):>7.2f} "
          f"{wsum:>9.3f} {x(wsum):>7.2f} {r['process_s']:>9.3f}")
print("   (RTF = simulated s / loop s; x sumo = uabs wall / plain sumo's stepping wall; process s = the whole uabs")
print("   process. embedded_learner is the real thing, the learner on the other core; embedded_minimal isolates")
print("   the live loop's own overhead. The goal is stated for the embedded runs.)")
if sumo_step <= 0:
    print("   note: plain sumo's stepping part came out <= 0 s (too short a span for the noise): lengthen WINDOWS or T")
