"""Shared helpers of the tests/live_tools tests: scenarios, free ports, processes we start.

Bologna (../shared/scenarios/bologna, or $UABS_BOLOGNA_DIR) is used through a one-hour flat
day scenario made by tools/make_day_scenario.py in a temporary folder: the same demand,
without the detectors and output options of its run.sumocfg (nothing is written next to it).
"""
import json
import os
import signal
import socket
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
SKIP = 77


def bologna_cfg():
    d = os.environ.get("UABS_BOLOGNA_DIR") or os.path.join(ROOT, "..", "shared", "scenarios", "bologna")
    return os.path.abspath(os.path.join(d, "joined", "run.sumocfg"))


def scenario(name, tmp):
    """The .sumocfg for 'default' or 'bologna' (None when Bologna is absent)."""
    if name == "default":
        return os.path.join(ROOT, "sumo_scenarios", "default", "default.sumocfg")
    src = bologna_cfg()
    if not os.path.exists(src):
        return None
    out = os.path.join(tmp, "bologna_hour")
    subprocess.run([sys.executable, os.path.join(ROOT, "tools", "make_day_scenario.py"), src, "--out", out,
                    "--hours", "1", "--profile", "flat"], check=True, stdout=subprocess.DEVNULL)
    return os.path.join(out, "day.sumocfg")


def skip_bologna():
    print("SKIP: Bologna scenario not found at %s (it lives in ../shared/scenarios; or run "
          "tools/fetch_bologna.sh and set UABS_BOLOGNA_DIR)" % bologna_cfg())
    return SKIP


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Procs:
    """The processes a test starts; stop() ends those still running, each by its pid."""

    def __init__(self):
        self.procs = []

    def start(self, cmd, log):
        p = subprocess.Popen(cmd, stdout=open(log, "w"), stderr=subprocess.STDOUT)
        self.procs.append(p)
        return p

    def stop(self):
        for p in self.procs:
            if p.poll() is None:
                os.kill(p.pid, signal.SIGKILL)
                p.wait()


def wait(p, timeout, what):
    try:
        return p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        raise AssertionError("%s did not finish within %d s" % (what, timeout))


def wait_for_lines(path, n, timeout):
    end = time.time() + timeout
    while time.time() < end:
        if os.path.exists(path) and sum(1 for _ in open(path)) >= n:
            return True
        time.sleep(0.1)
    return False


def plot_python():
    """A python3 with matplotlib (this one, else /usr/bin/python3 as the README runs the tools), or None."""
    for exe in (sys.executable, "/usr/bin/python3"):
        if os.access(exe, os.X_OK) and subprocess.run([exe, "-c", "import matplotlib"], stdout=subprocess.DEVNULL,
                                                      stderr=subprocess.DEVNULL).returncode == 0:
            return exe
    return None


def write_json(path, obj, lines=False):
    """`obj` as JSON at `path` (its folders made), or one JSON line per element with lines=True."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        if lines:
            f.writelines(json.dumps(o) + "\n" for o in obj)
        else:
            json.dump(obj, f, indent=1)
