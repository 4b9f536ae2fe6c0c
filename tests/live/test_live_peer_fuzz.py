"""ctest Live.PeerFuzz: whatever a TraCI server sends, `uabs live --connect` ends cleanly.

    python3 tests/live/test_live_peer_fuzz.py UABS [--quick]

One session of `uabs live --connect` with a real `sumo` server (the bundled scenario, two
short windows) is recorded (tests/live_tools/traci_replay.py record). Then a fake server
replays it, answer for answer, up to answer K, which it replaces by a hostile one: zero,
tiny, negative and huge length prefixes, answers cut short (then closed, or then silent),
a wrong status id or result, random content behind a valid status, random bytes, valid
framing around random bytes, trailing bytes, silence, a length longer than what comes,
SUMO's own error status, and a clean close. K runs over every answer of the start (the
handshake, setOrder, subscriptions, the net's edges, options) and answers to steps in both
windows. Every case must end by itself with exit status 2 (a clean close after the start:
0, cause server_closed), never by a signal (also not the worker process: no "crashed"), and
with run.jsonl's end line: cause peer_protocol_error for the protocol breaks, sumo_failed
naming the silence for the silent ones, sumo_failed for SUMO's error status. The replay
must not diverge before K (uabs asks the same as when it was recorded). At least 200
hostile answers (--quick: a sample, for a manual check).
"""
import json
import os
import random
import subprocess
import sys
import tempfile
import time

import live_test_util as t

lu = t.lu
REPLAY = os.path.join(t.TOOLS, "traci_replay.py")
sys.path.insert(0, t.TOOLS)
import traci_replay  # noqa: E402

OPTIONS = ["--windows", "2", "--seed", "5", "--step-timeout", "1", *t.quick(20, 1, 0.3, ["live.min_window_steps=10"])]


def wait_listening(port, proc, timeout=60):
    end = time.time() + timeout
    while time.time() < end:
        if proc.poll() is not None:
            return False
        with open("/proc/net/tcp") as f:
            if any(l.split()[1].endswith(":%04X" % port) and l.split()[3] == "0A" for l in f.readlines()[1:]):
                return True
        time.sleep(0.05)
    return False


def record_session(uabs, tmp):
    """The recorded session (requests, answers) of a run with a real sumo server."""
    procs = lu.Procs()
    sumo_port, rec_port = lu.free_port(), lu.free_port()
    session = os.path.join(tmp, "session.json")
    try:
        sumo = procs.start(["sumo", "-c", os.path.join(lu.ROOT, "sumo_scenarios", "default", "default.sumocfg"),
                            "--remote-port", str(sumo_port), "--num-clients", "1", "--seed", "42",
                            "--no-step-log", "true"], os.path.join(tmp, "sumo.log"))
        if not wait_listening(sumo_port, sumo):
            t.fail("sumo did not listen:\n" + open(os.path.join(tmp, "sumo.log")).read()[-2000:])
        rec = procs.start([t.PY, REPLAY, "record", "--listen", str(rec_port), "--to", "localhost:%d" % sumo_port,
                           "--out", session], os.path.join(tmp, "record.log"))
        if not wait_listening(rec_port, rec):
            t.fail("the recorder did not listen")
        t.run_live(uabs, os.path.join(tmp, "recorded"), "--connect", "localhost:%d" % rec_port, *OPTIONS)
        if lu.wait(rec, 60, "the recorder") != 0:
            t.fail("the recorder failed:\n" + open(os.path.join(tmp, "record.log")).read())
        lu.wait(sumo, 60, "sumo after its client closed")
    finally:
        procs.stop()
    s = json.load(open(session))
    return [bytes.fromhex(h) for h in s["requests"]], [bytes.fromhex(h) for h in s["answers"]], session


def command_of(request):
    return request[5] if request[4] else request[9]


def indices(requests, answers, rng):
    """Every answer of the start, and answers to steps in both windows (not the close)."""
    steps = [i for i, r in enumerate(requests) if command_of(r) == 0x02]
    if len(steps) < 30 or len(answers) != len(requests):
        t.fail("the recorded session has %d requests, %d answers, %d steps" % (len(requests), len(answers), len(steps)))
    start = list(range(steps[0]))
    later = [steps[0], steps[1]] + sorted(rng.sample(steps[2:-1], 3))  # the first steps, and some of both windows
    return start + later, steps[0]


def expected(mutation, started):
    """(exit status, cause, a text the message holds) of a case."""
    if mutation == "close":
        return (0, "server_closed", "closed the connection") if started else (2, "sumo_failed", "closed the connection")
    if mutation in traci_replay.SILENT:
        return 2, "sumo_failed", "no answer to"
    if mutation == "error":
        return 2, "sumo_failed", "fake server: this command failed"
    return 2, "peer_protocol_error", "TraCI protocol"


def run_case(uabs, tmp, session, k, mutation, seed):
    port = lu.free_port()
    log = os.path.join(tmp, "replay-%d-%s.json" % (k, mutation))
    state = os.path.join(tmp, "case-%d-%s" % (k, mutation))
    server = subprocess.Popen([t.PY, REPLAY, "serve", "--listen", str(port), "--session", session, "--at", str(k),
                               "--mutation", mutation, "--seed", str(seed), "--log", log],
                              stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    try:
        if not wait_listening(port, server):
            t.fail("the fake server did not listen (case %d %s)" % (k, mutation))
        p = subprocess.run(t.live_cmd(uabs, state, "--connect", "localhost:%d" % port, *OPTIONS),
                           capture_output=True, text=True, timeout=120)
        lu.wait(server, 60, "the fake server")
    finally:
        if server.poll() is None:
            server.kill()
            server.wait()
    return p, t.lines(os.path.join(state, "live", "run.jsonl")), json.load(open(log))


def check_case(p, run, replay, k, mutation, first_step):
    what = "case K=%d %s" % (k, mutation)
    if p.returncode < 0:
        t.fail("%s: uabs died by signal %d:\n%s" % (what, -p.returncode, p.stderr[-2000:]))
    if replay["diverged"]:
        t.fail("%s: the replay diverged: %s" % (what, replay["diverged"]))
    if not run or run[-1].get("event") != "end" or not run[-1].get("message"):
        t.fail("%s: no end line in run.jsonl: %s\n%s" % (what, run[-1:] if run else run, p.stderr[-2000:]))
    started = any(l.get("event") == "start" and "sumo" in l and "error" not in l for l in run)
    delivered = k + 1 if mutation == "trailing" else k  # trailing bytes come after a whole answer
    if started != (delivered >= first_step):
        t.fail("%s: started %s, but the first step's answer is %d" % (what, started, first_step))
    code, cause, text = expected(mutation, started)
    end = run[-1]
    if p.returncode != code or end["cause"] != cause or text not in end["message"] or "worker process" in end["message"]:
        t.fail("%s: exit %d, end %s (expected exit %d, cause %s, message with %r)\n%s"
               % (what, p.returncode, json.dumps(end)[:800], code, cause, text, p.stderr[-1500:]))
    if end["message"] not in p.stderr and end["message"][:200] not in p.stderr:
        t.fail("%s: the message is not on stderr:\n%s" % (what, p.stderr[-1500:]))


def main():
    uabs = sys.argv[1]
    quick = "--quick" in sys.argv
    rng = random.Random(20)
    with tempfile.TemporaryDirectory() as tmp:
        requests, answers, session = record_session(uabs, tmp)
        ks, first_step = indices(requests, answers, rng)
        cases = [(k, m) for k in ks for m in traci_replay.MUTATIONS]
        if quick:
            cases = rng.sample(cases, 20)
        hostile = 0
        causes = {}
        started = time.time()
        for n, (k, m) in enumerate(cases):
            p, run, replay = run_case(uabs, tmp, session, k, m, seed=1000 + n)
            check_case(p, run, replay, k, m, first_step)
            hostile += m != "close"
            causes[run[-1]["cause"]] = causes.get(run[-1]["cause"], 0) + 1
        print("%d cases (%d hostile answers at %d places of a %d-answer session, the start's %d and %d steps) in %.0f s: %s"
              % (len(cases), hostile, len(ks), len(answers), first_step, len(ks) - first_step, time.time() - started,
                 json.dumps(causes, sort_keys=True)))
        if not quick and hostile < 200:
            t.fail("only %d hostile answers" % hostile)
    print("PASS: every hostile answer ended uabs live cleanly (exit 2, run.jsonl's end line, no signal)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
