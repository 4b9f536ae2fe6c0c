"""ctest Live.Resume: `kill -9` of `uabs live` during window 2, then a restart.

    python3 tests/live/test_live_resume.py UABS default|bologna

On the bundled scenario or Bologna joined, T = 60, synchronous, paced (--realtime) so that window 2 is
being flown when the kill comes:
- windows committed before the kill (0 and 1) are not learned again after the restart;
- the restart says where the stream resumed (run.jsonl: the next window, the learned
  count, the simulated time fast-forwarded), numbers windows on from there, and the
  restarted simulation is the same traffic (its first window starts at the SUMO clock
  where the last flown window ended);
- every window in tasks.jsonl is there once, and the checkpoint counts them all.
"""
import json
import os
import signal
import sys
import tempfile
import time

import live_test_util as t

lu = t.lu


def main():
    uabs, _, cfg, rate = t.launch_args(sys.argv)
    with tempfile.TemporaryDirectory() as tmp:
        state = os.path.join(tmp, "state")
        args = ["--sumocfg", cfg, *t.quick(60, 3, rate, ["live.synchronous=true"])]
        procs = lu.Procs()
        try:
            live = procs.start(t.live_cmd(uabs, state, "--realtime", "20", *args), os.path.join(tmp, "a.log"))
            tasks_file = os.path.join(state, "live", "tasks.jsonl")
            if not lu.wait_for_lines(tasks_file, 2, 300):
                t.fail("windows 0 and 1 were not learned:\n" + open(os.path.join(tmp, "a.log")).read()[-3000:])
            time.sleep(0.5)  # into window 2 (3 s at --realtime 20)
            os.kill(live.pid, signal.SIGKILL)
            live.wait()
        finally:
            procs.stop()
        before = t.lines(tasks_file)
        flown_before = t.lines(os.path.join(state, "live", "windows.jsonl"))
        learned_before = [k["window"] for k in before]
        if learned_before[:2] != [0, 1]:
            t.fail("before the kill: learned %s" % learned_before)
        t.run_live(uabs, state, "--windows", "2", *args)
        after = t.lines(tasks_file)
        windows = [k["window"] for k in after if not k.get("skipped")]
        if len(windows) != len(set(windows)):
            t.fail("a window was learned twice: %s" % windows)
        if windows[:len(learned_before)] != learned_before:
            t.fail("the windows learned before the kill changed: %s -> %s" % (learned_before, windows))
        runs = t.lines(os.path.join(state, "live", "run.jsonl"))
        start = [r for r in runs if r["event"] == "start"]
        if len(start) != 2:
            t.fail("run.jsonl: %d starts" % len(start))
        resumed = start[1]["resumed"]
        last_flown = flown_before[-1]
        if resumed["learned"] < 2 or resumed["next_window"] != last_flown["window"] + 1:
            t.fail("resume point %s after the last flown window %d" % (resumed, last_flown["window"]))
        if abs(resumed["elapsed_s"] - last_flown["elapsed_end_s"]) > 1e-9:
            t.fail("fast-forward %s s, the last flown window ended at %s s" % (resumed["elapsed_s"], last_flown["elapsed_end_s"]))
        flown = t.lines(os.path.join(state, "live", "windows.jsonl"))
        first_new = flown[len(flown_before)]
        if first_new["window"] != resumed["next_window"] or first_new["sim_begin_s"] != last_flown["sim_end_s"]:
            t.fail("the restarted stream begins at window %d, SUMO %s s; the last one ended at %s s" %
                   (first_new["window"], first_new["sim_begin_s"], last_flown["sim_end_s"]))
        ck = json.load(open(os.path.join(state, "checkpoint.json")))
        if ck["tasks_done"] != len(windows):
            t.fail("checkpoint counts %d windows, tasks.jsonl %d" % (ck["tasks_done"], len(windows)))
        print("killed after %s learned; resumed at window %d (%.0f s fast-forwarded); learned %s" %
              (learned_before, resumed["next_window"], resumed["elapsed_s"], windows))
    print("PASS: live resume after kill -9")
    return 0


if __name__ == "__main__":
    sys.exit(main())
