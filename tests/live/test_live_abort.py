"""ctest Live.SumoAbort: a net on which SUMO 1.15 aborts ends `uabs live` as sumo_failed.

    python3 tests/live/test_live_abort.py UABS

The bundled net with the first two <request> lines of a junction swapped (index 1 before
index 0) makes SUMO abort at load: an assertion in NLJunctionControlBuilder::addLogicItem
(the requests must come in order), in the sumo binary and in libsumo alike. Embedded
(libsumo in the live process) the abort used to kill uabs with SIGABRT at every start and
nothing in run.jsonl; now the watched worker dies and the command's process writes the end
line. Checked: exit status 2 (never a signal), run.jsonl's last line an end line with cause
sumo_failed, a message naming the signal and SUMO's assertion; a second start ends the same
way (one end line per start, nothing else changed: no crash loop, no checkpoint); the TraCI
backend on the same net ends the same way with the server's death; and SUMO itself aborts
on this net (so the test's input is what it claims).
A worker that dies by a signal mid-run (SIGSEGV sent to the pid in <state>/lock): embedded,
cause sumo_failed (libsumo runs there); over TraCI, cause crashed, and its launched server
dies with it; both exit 2.
A hang of embedded SUMO (a net that takes seconds to load, --step-timeout 0.1): the watchdog
ends the worker with status 4 (libsumo cannot be interrupted), and the command's process
now writes the end line too (sumo_failed) and exits 4.
"""
import gzip
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

import live_test_util as t

lu = t.lu


def aborting_scenario(tmp):
    """The bundled scenario on its net with one junction's first two requests swapped."""
    src = gzip.open(os.path.join(lu.ROOT, "sumo_scenarios", "default", "default.net.xml.gz")).read().decode()
    m = re.search(r'(<request index=")0("[^\n]*\n\s*<request index=")1(")', src)
    if not m:
        t.fail("no junction with two requests in the bundled net")
    net = os.path.join(tmp, "abort.net.xml")
    with open(net, "w") as f:
        f.write(src[:m.start()] + m.group(1) + "1" + m.group(2) + "0" + m.group(3) + src[m.end():])
    cfg = os.path.join(tmp, "abort.sumocfg")
    routes = os.path.join(lu.ROOT, "sumo_scenarios", "default", "background.rou.xml.gz")
    with open(cfg, "w") as f:
        f.write('<configuration><input><net-file value="%s"/><route-files value="%s"/></input>'
                '<time><begin value="0"/><end value="3600"/></time></configuration>\n' % (net, routes))
    return net, cfg


def hang(uabs, tmp):
    net = os.path.join(tmp, "big.net.xml")
    subprocess.run(["netgenerate", "--grid", "--grid.number", "60", "--grid.length", "100", "-o", net],
                   check=True, capture_output=True, timeout=300)
    cfg = os.path.join(tmp, "big.sumocfg")
    with open(cfg, "w") as f:
        f.write('<configuration><input><net-file value="%s"/></input><time><end value="100"/></time></configuration>\n' % net)
    state = os.path.join(tmp, "hang")
    p = run(uabs, state, "--sumocfg", cfg, "--windows", "1", "--step-timeout", "0.1", "--connect-timeout", "0.1",
            *t.quick(30, 1, 0.3))
    lines = t.lines(os.path.join(state, "live", "run.jsonl"))
    if p.returncode != 4 or not lines or lines[-1].get("cause") != "sumo_failed" or "hang watchdog" not in lines[-1]["message"]:
        t.fail("hang: exit %d, run.jsonl %s\n%s" % (p.returncode, lines, p.stderr[-2000:]))
    if "did not finish the start within 0.1 s" not in p.stderr:
        t.fail("hang: the watchdog's message is not on stderr:\n" + p.stderr[-2000:])
    print("hang: exit 4, %s" % lines[-1]["message"][:160])


def worker_killed(uabs, tmp, backend, cause):
    state = os.path.join(tmp, "segv-" + backend)
    procs = lu.Procs()
    try:
        live = procs.start(t.live_cmd(uabs, state, "--sumocfg", os.path.join(lu.ROOT, "sumo_scenarios", "default",
                                                                              "default.sumocfg"),
                                      "--backend", backend, "--realtime", "20", "--windows", "5", *t.quick(60, 1, 0.3)),
                           os.path.join(tmp, "segv-%s.log" % backend))
        if not lu.wait_for_lines(os.path.join(state, "live", "run.jsonl"), 1, 120):
            t.fail("%s: no start line" % backend)
        worker = int(open(os.path.join(state, "lock")).read().strip())
        if worker == live.pid:
            t.fail("the lock is held by the command's process, not by its worker")
        os.kill(worker, signal.SIGSEGV)
        rc = lu.wait(live, 120, "uabs live after its worker's SIGSEGV")
    finally:
        procs.stop()
    run = t.lines(os.path.join(state, "live", "run.jsonl"))
    end = run[-1]
    if rc != 2 or end.get("event") != "end" or end.get("cause") != cause or "signal 11" not in end.get("message", ""):
        t.fail("%s: exit %d, end %s" % (backend, rc, end))
    server = run[0]["sumo"]["server_pid"]
    if server:
        time.sleep(0.5)
        if os.path.exists("/proc/%d" % server) and "zombie" not in open("/proc/%d/status" % server).read():
            t.fail("%s: the launched server %d outlived the worker" % (backend, server))
    print("%s worker killed: exit 2, %s: %s" % (backend, cause, end["message"][:120]))


def run(uabs, state, *args):
    p = subprocess.run(t.live_cmd(uabs, state, *args), capture_output=True, text=True, timeout=300)
    if p.returncode < 0:
        t.fail("uabs live died by signal %d:\n%s" % (-p.returncode, p.stderr[-2000:]))
    return p


def check_end(p, state, starts, needle):
    lines = t.lines(os.path.join(state, "live", "run.jsonl"))
    ends = [l for l in lines if l.get("event") == "end"]
    if p.returncode != 2 or len(ends) != starts or lines[-1].get("event") != "end":
        t.fail("exit %d, run.jsonl %s\n%s" % (p.returncode, lines, p.stderr[-2000:]))
    end = lines[-1]
    if end["cause"] != "sumo_failed" or needle not in end["message"] or "Assertion" not in end["message"]:
        t.fail("end line: %s" % end)
    if "Assertion" not in p.stderr:
        t.fail("SUMO's assertion is not on stderr:\n%s" % p.stderr[-2000:])
    return end


def main():
    uabs = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        net, cfg = aborting_scenario(tmp)
        sumo = subprocess.run(["sumo", "-n", net, "--end", "5"], capture_output=True, text=True, timeout=120)
        if sumo.returncode != -6 or "Assertion" not in sumo.stderr:
            t.fail("sumo must abort on %s: exit %d\n%s" % (net, sumo.returncode, sumo.stderr[-1000:]))
        args = ["--sumocfg", cfg, "--windows", "1", *t.quick(30, 1, 0.3)]
        state = os.path.join(tmp, "embedded")
        for starts in (1, 2):  # a restart (a supervisor's) ends the same way
            end = check_end(run(uabs, state, *args), state, starts, "signal 6 (Aborted)")
        windows = os.path.join(state, "windows")
        if os.path.exists(os.path.join(state, "checkpoint.json")) or (os.path.isdir(windows) and os.listdir(windows)):
            t.fail("the aborted starts left a checkpoint or windows behind")
        print("embedded: %s" % end["message"][:240])
        state = os.path.join(tmp, "traci")
        end = check_end(run(uabs, state, *args, "--backend", "traci"), state, 1, "killed by signal 6")
        print("traci: %s" % end["message"][:240])
        worker_killed(uabs, tmp, "embedded", "sumo_failed")
        worker_killed(uabs, tmp, "traci", "crashed")
        hang(uabs, tmp)
    print("PASS: SUMO's abort ends uabs live with sumo_failed and exit 2, embedded and over TraCI; a hang with exit 4")
    return 0


if __name__ == "__main__":
    sys.exit(main())
