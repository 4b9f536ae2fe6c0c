"""ctest Live.SharedServer: a server uabs launches for other clients goes on after uabs.

    python3 tests/live/test_live_shared_server.py UABS

`uabs live --backend traci --num-clients 2 --port P --windows 2` and a second TraCI client
(tests/live_tools/traci_client.py, order 2) that steps the simulation much longer than
uabs's two windows. After its windows uabs closes its connection, writes its end line, says
that the server goes on, and exits only when the server has ended: the other client must
have stepped all of its steps (it was killed with the server 5 s after uabs's end before;
it paces itself so that it needs longer),
and uabs exits 0 after it. A server started for other clients is stopped with uabs when
uabs is stopped (SIGTERM before the end): checked too.
"""
import os
import signal
import sys
import tempfile
import time

import live_test_util as t

lu = t.lu
CLIENT = os.path.join(t.TOOLS, "traci_client.py")


def shared_run(uabs, tmp, name, steps, windows, stop_after=None):
    state = os.path.join(tmp, name)
    port = lu.free_port()
    procs = lu.Procs()
    log = os.path.join(tmp, name + ".log")
    try:
        live = procs.start(t.live_cmd(uabs, state, "--sumocfg", os.path.join(lu.ROOT, "sumo_scenarios", "default",
                                                                              "default.sumocfg"),
                                      "--backend", "traci", "--num-clients", "2", "--port", str(port), "--windows", str(windows),
                                      *t.quick(30, 1, 0.3)), log)
        other = procs.start([t.PY, CLIENT, "--port", str(port), "--order", "2", "--steps", str(steps), "--pace", "0.005",
                             "--out", os.path.join(tmp, name + ".jsonl")], os.path.join(tmp, name + "-client.log"))
        if stop_after is not None:
            if not lu.wait_for_lines(os.path.join(state, "live", "run.jsonl"), 1, 120):
                t.fail("uabs did not start:\n" + open(log).read()[-2000:])
            time.sleep(stop_after)
            os.kill(live.pid, signal.SIGTERM)
        rc_other = lu.wait(other, 300, "the other client")
        done_other = time.time()
        rc = lu.wait(live, 120, "uabs live")
        done = time.time()
    finally:
        procs.stop()
    steps_done = len(t.lines(os.path.join(tmp, name + ".jsonl")))
    return rc, open(log).read(), t.lines(os.path.join(state, "live", "run.jsonl")), rc_other, steps_done, done - done_other


def main():
    uabs = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        steps = 2400  # far beyond uabs's warm-up (300 s) and two windows of 30 steps: >= 10 s more
        rc, log, run, rc_other, done, after = shared_run(uabs, tmp, "windows", steps, 2)
        if rc != 0 or run[-1].get("cause") != "windows":
            t.fail("uabs: exit %d, %s\n%s" % (rc, run[-1:], log[-2000:]))
        if rc_other != 0 or done != steps:
            t.fail("the other client stepped %d of %d steps (exit %d): the server did not go on\n%s"
                   % (done, steps, rc_other, open(os.path.join(tmp, "windows-client.log")).read()[-1500:]))
        if "goes on with its other TraCI clients" not in log or after < 0:
            t.fail("uabs did not wait for the server:\n" + log[-2000:])
        print("the other client stepped all %d steps; uabs exited %.1f s after it" % (steps, after))
        rc, log, run, rc_other, done, _ = shared_run(uabs, tmp, "stopped", steps, 40, stop_after=0.5)
        if rc != 0 or run[-1].get("cause") != "stopped" or rc_other == 0 or done >= steps:
            t.fail("stopped: uabs exit %d, %s; the other client exit %d after %d steps\n%s"
                   % (rc, run[-1:], rc_other, done, log[-2000:]))
        print("stopped uabs: the server ended with it (the other client stopped after %d steps)" % done)
    print("PASS: a launched server goes on with its other clients after uabs's end, and ends with a stopped uabs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
