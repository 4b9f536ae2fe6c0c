"""ctest Live.ConnectFaults: what a SUMO user trips over with `uabs live --connect`.

    python3 tests/live/test_live_connect_faults.py UABS

- a closed port: one clear error within seconds (it took 29.5 s and 30 "Retrying" lines);
- --connect-timeout: uabs waits for a server that starts listening later, and flies;
- a server that accepts and says nothing: "no answer to the TraCI handshake within 2 s"
  (it read "peer shutdown");
- joined at t = 0: the simulation fills up in window 0, which is not cut as abrupt (it was,
  after 60 steps);
- a second uabs on a state folder names the command that holds it ("another uabs live");
- --help says that --windows counts this run.
Every failing case: exit status 2 and run.jsonl's end line. Servers are started on free
ports and stopped by their pids.
"""
import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

import live_test_util as t

lu = t.lu
CFG = os.path.join(lu.ROOT, "sumo_scenarios", "default", "default.sumocfg")


def live(uabs, state, *args, timeout=300):
    start = time.time()
    p = subprocess.run(t.live_cmd(uabs, state, *args), capture_output=True, text=True, timeout=timeout)
    if p.returncode < 0:
        t.fail("uabs live died by signal %d:\n%s" % (-p.returncode, p.stderr[-2000:]))
    return p, time.time() - start


def end_line(state):
    lines = t.lines(os.path.join(state, "live", "run.jsonl"))
    if not lines or lines[-1].get("event") != "end":
        t.fail("no end line in %s: %s" % (state, lines[-1:]))
    return lines[-1]


def sumo_server(procs, tmp, port, name):
    return procs.start(["sumo", "-c", CFG, "--remote-port", str(port), "--num-clients", "1", "--seed", "42"],
                       os.path.join(tmp, name + ".log"))


def closed_port(uabs, tmp):
    state = os.path.join(tmp, "closed")
    p, took = live(uabs, state, "--connect", "localhost:%d" % lu.free_port(), "--windows", "1")
    out = p.stdout + p.stderr
    errors = [l for l in p.stderr.splitlines() if "cannot connect" in l]
    end = end_line(state)
    if p.returncode != 2 or took > 5 or "Retrying" in out or len(errors) != 1:
        t.fail("closed port: exit %d after %.1f s, %d error lines:\n%s" % (p.returncode, took, len(errors), out[-2000:]))
    if end["cause"] != "sumo_failed" or "connection refused" not in end["message"] or "--connect-timeout" not in end["message"]:
        t.fail("closed port: end line %s" % end)
    print("closed port: exit 2 after %.1f s: %s" % (took, errors[0][:160]))


def late_server(uabs, tmp):
    state = os.path.join(tmp, "late")
    port = lu.free_port()
    procs = lu.Procs()
    timer = threading.Timer(2.0, lambda: sumo_server(procs, tmp, port, "late"))
    try:
        timer.start()
        p, took = live(uabs, state, "--connect", "localhost:%d" % port, "--connect-timeout", "30", "--windows", "1",
                       *t.quick(30, 1, 0.3))
    finally:
        timer.cancel()
        timer.join()
        procs.stop()
    if p.returncode != 0 or end_line(state)["cause"] != "windows" or took < 2:
        t.fail("late server: exit %d after %.1f s:\n%s" % (p.returncode, took, p.stderr[-2000:]))
    print("late server: waited for it, flew 1 window in %.1f s" % took)


def silent_server(uabs, tmp):
    state = os.path.join(tmp, "silent")
    lsock = socket.socket()
    lsock.bind(("127.0.0.1", 0))
    lsock.listen(1)
    port = lsock.getsockname()[1]
    held = []
    threading.Thread(target=lambda: held.append(lsock.accept()), daemon=True).start()  # accepts, says nothing
    try:
        p, took = live(uabs, state, "--connect", "localhost:%d" % port, "--step-timeout", "2", "--windows", "1")
    finally:
        lsock.close()
        for c, _ in held:
            c.close()
    end = end_line(state)
    text = "no answer to the TraCI handshake (getVersion) within 2 s"
    if p.returncode != 2 or end["cause"] != "sumo_failed" or text not in end["message"] or "peer shutdown" in end["message"]:
        t.fail("silent server: exit %d, end %s\n%s" % (p.returncode, end, p.stderr[-1500:]))
    if took > 10:
        t.fail("silent server: %.1f s" % took)
    print("silent server: exit 2 after %.1f s: %s" % (took, end["message"][-160:]))


def joined_at_zero(uabs, tmp):
    state = os.path.join(tmp, "zero")
    port = lu.free_port()
    procs = lu.Procs()
    try:
        sumo_server(procs, tmp, port, "zero")
        # the default cut rules (abrupt factor 2, 60 steps), T = 120: window 0 sees the net fill up
        p, _ = live(uabs, state, "--connect", "localhost:%d" % port, "--connect-timeout", "30", "--windows", "2",
                    "--set", "live.window_steps=120", "--set", "live.episodes=1", "--set", "live.penetration_rate=0.3")
    finally:
        procs.stop()
    windows = t.lines(os.path.join(state, "live", "windows.jsonl"))
    if p.returncode != 0 or len(windows) != 2:
        t.fail("joined at t = 0: exit %d, %d windows\n%s" % (p.returncode, len(windows), p.stderr[-2000:]))
    w0 = windows[0]
    if w0["sim_begin_s"] != 0.0 or w0["ground_users"]["min"] != 0 or w0["cut"] != "length" or w0["steps"] != 120:
        t.fail("joined at t = 0: window 0 %s" % {k: w0[k] for k in ("sim_begin_s", "ground_users", "cut", "steps")})
    print("joined at t = 0: window 0 %s, ground users %s" % (w0["cut"], w0["ground_users"]))


def lock_message(uabs, tmp):
    state = os.path.join(tmp, "locked")
    procs = lu.Procs()
    try:
        args = ["--sumocfg", CFG, "--windows", "5", *t.quick(60, 1, 0.3)]
        first = procs.start(t.live_cmd(uabs, state, "--realtime", "20", *args), os.path.join(tmp, "first.log"))
        if not lu.wait_for_lines(os.path.join(state, "live", "run.jsonl"), 1, 120):
            t.fail("the first run did not start:\n" + open(os.path.join(tmp, "first.log")).read()[-2000:])
        p, _ = live(uabs, state, *args)  # the same settings: only the lock is in the way
        holder = open(os.path.join(state, "lock")).read().strip()
        want = "in use by another uabs live (pid %s)" % holder
        if p.returncode != 1 or want not in p.stderr:
            t.fail("second run: exit %d, stderr %s (wanted %r)" % (p.returncode, p.stderr[-800:], want))
        os.kill(first.pid, signal.SIGTERM)
        rc = lu.wait(first, 120, "the first run after SIGTERM")
    finally:
        procs.stop()
    if rc != 0 or end_line(state)["cause"] != "stopped":
        t.fail("the first run: exit %d, end %s" % (rc, end_line(state)))
    print("lock: %s; the holder stopped by SIGTERM with exit 0" % want)


def main():
    uabs = sys.argv[1]
    help_text = subprocess.run([uabs, "live", "--help"], capture_output=True, text=True).stdout
    if "of this run" not in help_text or "--connect-timeout" not in help_text:
        t.fail("uabs live --help:\n" + help_text)
    with tempfile.TemporaryDirectory() as tmp:
        closed_port(uabs, tmp)
        silent_server(uabs, tmp)
        late_server(uabs, tmp)
        joined_at_zero(uabs, tmp)
        lock_message(uabs, tmp)
    print("PASS: closed and silent servers, a late server, t = 0, the lock message")
    return 0


if __name__ == "__main__":
    sys.exit(main())
