"""Shared helpers of the `uabs live` tests (tests/live): the binary, runs, JSON Lines.

The scenario, port and process helpers are tests/live_tools/live_util.py's.
"""
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "live_tools"))
import live_util as lu  # noqa: E402

TOOLS = os.path.join(HERE, "..", "live_tools")
PY = sys.executable


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def lines(path):
    if not os.path.exists(path):
        return []
    return [json.loads(l) for l in open(path) if l.strip()]


def bologna_run_cfg():
    """Bologna joined's own run.sumocfg (uabs redirects its outputs), or None."""
    cfg = lu.bologna_cfg()
    return cfg if os.path.exists(cfg) else None


def live_cmd(uabs, state, *args):
    return [uabs, "live", "urban", "--state", state] + list(args)


def run_live(uabs, state, *args, timeout=600):
    p = subprocess.run(live_cmd(uabs, state, *args), capture_output=True, text=True, timeout=timeout)
    if p.returncode != 0:
        fail("uabs live exited %d:\n%s\n%s" % (p.returncode, p.stdout, p.stderr[-3000:]))
    return p


def quick(window_steps=60, episodes=5, penetration=None, extra=()):
    """--set options of a quick run (T, N, penetration)."""
    s = ["--set", "live.window_steps=%d" % window_steps, "--set", "live.episodes=%d" % episodes,
         "--set", "live.min_window_steps=%d" % min(window_steps, 30), "--set", "live.abrupt_factor=1000000"]
    if penetration is not None:
        s += ["--set", "live.penetration_rate=%s" % penetration]
    for e in extra:
        s += ["--set", e]
    return s


def scenario_args(name):
    """(sumocfg for uabs live, --set penetration) of 'default' or 'bologna'; None if absent."""
    if name == "default":
        return os.path.join(lu.ROOT, "sumo_scenarios", "default", "default.sumocfg"), 0.3
    cfg = bologna_run_cfg()
    return (cfg, 0.05) if cfg else None


def launch_args(argv):
    """(uabs, scenario name, sumocfg, penetration) of a test's command line
    `UABS [default|bologna]`; exits 77 (skipped) when Bologna is asked for and absent."""
    uabs, name = argv[1], (argv[2] if len(argv) > 2 else "default")
    sc = scenario_args(name)
    if sc is None:
        sys.exit(lu.skip_bologna())
    return (uabs, name) + sc

