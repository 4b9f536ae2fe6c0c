"""What bench/dist_bench.py and bench/fleet_live_bench.py share: running `uabs live` as a
separate process, reading its state folder back and the machine's facts (cores, CPU, the
load average sampled during the run, SUMO's version, the git commit)."""
import json
import os
import statistics
import subprocess
import sys
import threading
import time


def fail(prog, msg):
    print(f"{prog}: {msg}", file=sys.stderr)
    sys.exit(1)


def jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def run(prog, cmd, console_path):
    """Runs cmd (stdout and stderr to console_path); its wall seconds. A failure ends the bench
    with the console's tail and the command."""
    t0 = time.perf_counter()
    with open(console_path, "wb") as console:
        code = subprocess.run(cmd, stdout=console, stderr=subprocess.STDOUT).returncode
    seconds = time.perf_counter() - t0
    if code != 0:
        with open(console_path, "rb") as f:
            sys.stderr.write(f.read().decode(errors="replace")[-3000:])
        fail(prog, f"exited with {code}: {' '.join(cmd)}")
    return seconds


def read_state(prog, state):
    """One run's (one rank's) state folder: run.jsonl's end line, the windows, the tasks and the
    resolved configuration; a run that did not end by its --windows ends the bench."""
    logs = os.path.join(state, "live")
    end = next((r for r in jsonl(os.path.join(logs, "run.jsonl")) if r.get("event") == "end"), None)
    if end is None or end.get("cause") != "windows":
        fail(prog, f"{state}: the run did not end by its windows: {end}")
    with open(os.path.join(state, "live.json")) as f:
        config = json.load(f)["config"]
    return {"state": state, "end": end, "config": config, "windows": jsonl(os.path.join(logs, "windows.jsonl")),
            "tasks": [t for t in jsonl(os.path.join(logs, "tasks.jsonl")) if "learner_s" in t]}


class LoadSampler:
    """The 1-minute load average, sampled every `period` s from start() to stop()."""

    def __init__(self, period=5.0):
        self.period, self.samples, self._stop = period, [], threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)

    def _loop(self):
        while True:
            self.samples.append(os.getloadavg()[0])
            if self._stop.wait(self.period):
                return

    def start(self):
        self.t0 = time.time()
        self._thread.start()
        return self

    def stop(self):
        self._stop.set()
        self._thread.join()
        self.seconds = time.time() - self.t0

    def text(self):
        s = self.samples
        return f"{min(s):.2f} / {statistics.median(s):.2f} / {max(s):.2f} (min / median / max of {len(s)} samples)"


def machine(commit, load):
    """One line of the machine's facts, for the table's header."""
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    try:
        sumo = subprocess.run(["sumo", "--version"], capture_output=True).stdout.decode().splitlines()[0]
    except (OSError, IndexError):
        sumo = "sumo ?"
    return (f"{os.cpu_count()} cores ({cpu}); 1-min load average during the run {load.text()}; {sumo}; "
            f"commit {commit}; {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime(load.t0))}, {load.seconds:.0f} s in all")


def median(xs):
    return statistics.median(xs) if xs else float("nan")
