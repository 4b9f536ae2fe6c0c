"""ctest Live.Restart: a restart flies over the stream's own scenario and settings, or refuses.

    python3 tests/live/test_live_restart.py UABS

On a copy of the bundled scenario (in a temporary folder, so that a file can change):
0. a bad --set on a first start names the --set and "uabs live's default settings", not
   the preset's scenario as if it ran;
1. a first run with --sumocfg and --log-steps: live.json records the .sumocfg, the digest of
   every file it reads, the operating area that ran and log.steps = true;
2. a restart with no --sumocfg flies the same .sumocfg (not the preset's scenario);
3. a restart with another --sumocfg is refused, naming both;
4. a restart after a route file changed is refused, naming that file;
5. --set of keys that may not change is refused, naming every such key; --set of a key
   that may change runs, and the start line records it under "changed".
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import live_test_util as t

lu = t.lu


def live(uabs, state, *args):
    return subprocess.run(t.live_cmd(uabs, state, *args), capture_output=True, text=True, timeout=600)


def refused(p, *words):
    out = p.stdout + p.stderr
    if p.returncode == 0:
        t.fail("a restart that must be refused ran:\n" + out[-2000:])
    for w in words:
        if w not in out:
            t.fail("the refusal does not name %r:\n%s" % (w, out[-2000:]))


def main():
    uabs = sys.argv[1]
    bundled, rate = t.scenario_args("default")
    with tempfile.TemporaryDirectory() as tmp:
        scen = os.path.join(tmp, "scenario")
        shutil.copytree(os.path.dirname(bundled), scen)
        cfg = os.path.join(scen, os.path.basename(bundled))
        state = os.path.join(tmp, "state")
        quick = t.quick(30, 1, rate, ["live.synchronous=true"])
        # 0. a bad --set over --sumocfg names the --set and live's defaults, not a scenario it does not run
        bad = subprocess.run([uabs, "live", "--state", os.path.join(tmp, "bad"), "--sumocfg", cfg,
                              "--set", "live.window_steps=1"], capture_output=True, text=True, timeout=120)
        refused(bad, "default settings", "--set live.window_steps=1", "live.window_steps")
        p = live(uabs, state, "--sumocfg", cfg, "--windows", "1", "--log-steps", *quick)
        if p.returncode != 0:
            t.fail("first run exited %d:\n%s" % (p.returncode, (p.stdout + p.stderr)[-3000:]))
        stored = json.load(open(os.path.join(state, "live.json")))
        sc = stored["scenario"]
        if sc["mode"] != "launch" or sc["sumocfg"] != os.path.realpath(cfg) and sc["sumocfg"] != cfg:
            t.fail("live.json scenario %s, ran %s" % (sc, cfg))
        files = {os.path.basename(f["file"]) for f in sc["inputs"]}
        if not {"default.sumocfg", "default.net.xml.gz", "background.rou.xml.gz"} <= files:
            t.fail("live.json digests %s" % sorted(files))
        if not stored["config"]["log"]["steps"]:
            t.fail("live.json says log.steps = false after --log-steps")
        run0 = [r for r in t.lines(os.path.join(state, "live", "run.jsonl")) if r["event"] == "start"][0]
        if stored["area"] != run0["area"]:
            t.fail("live.json area %s, the run's %s" % (stored["area"], run0["area"]))

        # 2. no --sumocfg: the stream's own scenario
        p = live(uabs, state, "--windows", "1", *quick)
        if p.returncode != 0:
            t.fail("restart without --sumocfg exited %d:\n%s" % (p.returncode, (p.stdout + p.stderr)[-3000:]))
        starts = [r for r in t.lines(os.path.join(state, "live", "run.jsonl")) if r["event"] == "start"]
        if starts[-1]["sumocfg"] != sc["sumocfg"]:
            t.fail("the restart flew %s, the stream %s" % (starts[-1]["sumocfg"], sc["sumocfg"]))

        # 3. another .sumocfg
        refused(live(uabs, state, "--sumocfg", bundled, "--windows", "1", *quick), "live.json", cfg, bundled)

        # 4. a route file changed under the same .sumocfg
        route = os.path.join(scen, "background.rou.xml.gz")
        with open(route, "ab") as f:
            f.write(b"\0")
        refused(live(uabs, state, "--windows", "1", *quick), "background.rou.xml.gz", "changed")
        shutil.copy(os.path.join(os.path.dirname(bundled), "background.rou.xml.gz"), route)

        # 5. --set: keys that may not change are all named; one that may runs and is recorded
        refused(live(uabs, state, "--windows", "1", *quick, "--set", "live.window_steps=40",
                     "--set", "reinforce.learning_rate=0.5"),
                "config.live.window_steps", "config.reinforce.learning_rate")
        p = live(uabs, state, "--windows", "1", *quick, "--set", "live.max_backlog=3")
        if p.returncode != 0:
            t.fail("restart with a key that may change exited %d:\n%s" % (p.returncode, (p.stdout + p.stderr)[-3000:]))
        starts = [r for r in t.lines(os.path.join(state, "live", "run.jsonl")) if r["event"] == "start"]
        if starts[-1]["changed"].get("config.live.max_backlog") != 3:
            t.fail("the start line's changed keys: %s" % starts[-1]["changed"])
        windows = [w["window"] for w in t.lines(os.path.join(state, "live", "windows.jsonl"))]
        if windows != list(range(len(windows))) or len(windows) != 3:
            t.fail("windows flown over the restarts: %s" % windows)
        print("live.json: %s, %d inputs digested; restarts refused and run as expected; windows %s" %
              (sc["sumocfg"], len(sc["inputs"]), windows))
    print("PASS: live restart keeps its scenario and settings")
    return 0


if __name__ == "__main__":
    sys.exit(main())
