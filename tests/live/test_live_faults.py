"""ctest Live.Faults: a SUMO that dies mid-run ends `uabs live` cleanly.

    python3 tests/live/test_live_faults.py UABS

Launch mode over TraCI (a `sumo` server uabs starts; its pid is in run.jsonl): after the
first window is learned, the server is killed with SIGKILL. uabs must end the run with
cause "sumo_failed" and SUMO's message in run.jsonl, exit with status 2, keep every line it
wrote, and leave a checkpoint that holds every window learned (tasks.jsonl and
checkpoint.json agree); a restart then resumes from it.
"""
import json
import os
import signal
import sys
import tempfile

import live_test_util as t

lu = t.lu


def main():
    uabs, _, cfg, rate = t.launch_args(sys.argv)
    with tempfile.TemporaryDirectory() as tmp:
        state = os.path.join(tmp, "state")
        args = ["--sumocfg", cfg, "--backend", "traci", *t.quick(60, 3, rate, ["live.synchronous=true"])]
        procs = lu.Procs()
        try:
            live = procs.start(t.live_cmd(uabs, state, "--realtime", "30", *args), os.path.join(tmp, "a.log"))
            if not lu.wait_for_lines(os.path.join(state, "live", "tasks.jsonl"), 1, 300):
                t.fail("no window learned:\n" + open(os.path.join(tmp, "a.log")).read()[-3000:])
            start = t.lines(os.path.join(state, "live", "run.jsonl"))[0]
            pid = start["sumo"]["server_pid"]
            if not isinstance(pid, int) or pid <= 0:
                t.fail("run.jsonl has no server pid: %s" % start["sumo"])
            os.kill(pid, signal.SIGKILL)  # the server uabs started, by its logged pid
            rc = lu.wait(live, 300, "uabs live after its SUMO died")
        finally:
            procs.stop()
        if rc != 2:
            t.fail("uabs live must exit 2 when SUMO dies, got %d:\n%s" % (rc, open(os.path.join(tmp, "a.log")).read()[-3000:]))
        end = t.lines(os.path.join(state, "live", "run.jsonl"))[-1]
        if end.get("event") != "end" or end.get("cause") != "sumo_failed" or not end.get("message"):
            t.fail("run.jsonl end line: %s" % end)
        learned = [k["window"] for k in t.lines(os.path.join(state, "live", "tasks.jsonl")) if not k.get("skipped")]
        ck = json.load(open(os.path.join(state, "checkpoint.json")))
        if ck["tasks_done"] != len(learned) or len(learned) < 1:
            t.fail("checkpoint %d windows, tasks.jsonl %s" % (ck["tasks_done"], learned))
        windows = t.lines(os.path.join(state, "live", "windows.jsonl"))
        if windows[-1]["cut"] != "sumo_failed":
            t.fail("the last window must be cut by the failure: %s" % windows[-1]["cut"])
        print("SUMO killed: cause %s (%s), %d windows learned and committed" % (end["cause"], end["message"][:80], len(learned)))
        t.run_live(uabs, state, "--windows", "1", *args)
        after = [k["window"] for k in t.lines(os.path.join(state, "live", "tasks.jsonl")) if not k.get("skipped")]
        if after[:len(learned)] != learned or len(after) != len(set(after)) or len(after) <= len(learned):
            t.fail("after the restart: %s (before %s)" % (after, learned))
    print("PASS: a dying SUMO ends the run cleanly; the restart resumes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
