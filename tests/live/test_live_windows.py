"""ctest Live.Windows.<name>: `uabs live` launches the simulation and cuts it into windows.

    python3 tests/live/test_live_windows.py UABS default|bologna

3 windows of T = 60 (synchronous: the learner hands over after each window):
- 3 windows in live/windows.jsonl and 3 tasks in live/tasks.jsonl, each with its live
  packets and every shadow method's packets on the same window;
- the deployed policy replayed on the window's trace with the live seeds collects exactly
  the live packets (the replay is the traffic that happened);
- a meta-update between windows (CoMPS learned each window), a checkpoint after each
  (versions 1, 2, 3) and the next window flown with the policy handed over (versions 0, 1, 2);
- the simulation was never reloaded: windows follow each other in SUMO's clock;
- run.jsonl holds the SUMO seed and warm-up that really ran.
Exit 77 (skipped) for bologna when the scenario is absent.
"""
import json
import os
import sys
import tempfile

import live_test_util as t

SHADOWS = ["transfer", "conventional", "greedy", "hover", "random", "centroid"]


def main():
    uabs, name, cfg, rate = t.launch_args(sys.argv)
    with tempfile.TemporaryDirectory() as tmp:
        state = os.path.join(tmp, "state")
        t.run_live(uabs, state, "--sumocfg", cfg, "--windows", "3", *t.quick(60, 5, rate, ["live.synchronous=true"]))
        windows = t.lines(os.path.join(state, "live", "windows.jsonl"))
        tasks = t.lines(os.path.join(state, "live", "tasks.jsonl"))
        runs = t.lines(os.path.join(state, "live", "run.jsonl"))
        if [w["window"] for w in windows] != [0, 1, 2]:
            t.fail("windows.jsonl: windows %s" % [w["window"] for w in windows])
        if [k["window"] for k in tasks] != [0, 1, 2] or [k["task"] for k in tasks] != [0, 1, 2]:
            t.fail("tasks.jsonl: %s" % [(k.get("window"), k.get("task")) for k in tasks])
        for w, k in zip(windows, tasks):
            if w["steps"] != 60 or w["cut"] != "length":
                t.fail("window %d: %d steps, cut %s" % (w["window"], w["steps"], w["cut"]))
            if sorted(k["methods"]) != sorted(["comps"] + SHADOWS):
                t.fail("window %d: methods %s" % (w["window"], sorted(k["methods"])))
            if k["live_packets"] != w["packets"] or k["methods"]["comps"]["packets"] != w["packets"]:
                t.fail("window %d: live %s, logged %s, replay of the deployed policy %s" %
                       (w["window"], w["packets"], k["live_packets"], k["methods"]["comps"]["packets"]))
            if not k["methods"]["comps"].get("meta_update"):
                t.fail("window %d: no meta-update" % w["window"])
            if k["checkpoint"] != k["task"] + 1:
                t.fail("window %d: checkpoint %s" % (w["window"], k["checkpoint"]))
            if w["policy"]["version"] != w["window"]:
                t.fail("window %d flew policy version %s (synchronous: the learner hands over after each window)" %
                       (w["window"], w["policy"]["version"]))
            for m in ("transfer", "conventional"):
                if "learned" not in k["methods"][m]:
                    t.fail("window %d: %s did not learn" % (w["window"], m))
        for a, b in zip(windows, windows[1:]):
            if b["sim_begin_s"] != a["sim_end_s"] or b["sim_begin_s"] <= a["sim_begin_s"]:
                t.fail("the clock does not run on: %s -> %s" % (a["sim_end_s"], b["sim_begin_s"]))
        greedy = sum(k["methods"]["greedy"]["packets"] for k in tasks)
        hover = sum(k["methods"]["hover"]["packets"] for k in tasks)
        if windows[0]["ground_users"]["mean"] <= 0:
            t.fail("no ground users in the area")
        ck = json.load(open(os.path.join(state, "checkpoint.json")))
        if ck["tasks_done"] != 3:
            t.fail("checkpoint.json: %s" % ck)
        start = runs[0]
        if start["event"] != "start" or not isinstance(start["sumo"]["seed"], int) or start["sumo"]["warmup_s"] != 300:
            t.fail("run.jsonl start line: %s" % start)
        if "--seed" not in start["sumo"]["arguments"] or runs[-1]["cause"] != "windows":
            t.fail("run.jsonl: %s" % runs)
        if os.listdir(os.path.join(state, "windows")):
            t.fail("learned windows' traces must be deleted: %s" % os.listdir(os.path.join(state, "windows")))
        print("3 windows, 3 tasks, live == replay for comps, greedy %d vs hover %d packets in total" % (greedy, hover))
    print("PASS: live windows on %s" % name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
