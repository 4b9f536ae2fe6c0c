#!/usr/bin/env python3
"""ctest LiveTools.TraciClients.<name>: several TraCI clients of one SUMO server see the
same traffic as a standalone run.

    python3 tests/live_tools/test_traci_client.py default|bologna

- two standalone runs (traci_client.py --sumocfg) of 100 steps compare equal
  (compare_positions.py exits 0), a run with another --seed differs (exits non-zero);
- a server `sumo -c CFG --remote-port P --num-clients 2` with two traci_client.py (orders 1
  and 2): both exit 0 and record the positions of the standalone run, exactly;
- a client whose server is killed mid-run exits with code 3 and says so, as does a client
  that finds no server.
Exit 77 (skipped) for bologna when the scenario is absent.
"""
import os
import signal
import subprocess
import sys
import tempfile

import live_util as lu

CLIENT = os.path.join(lu.HERE, "traci_client.py")
COMPARE = os.path.join(lu.HERE, "compare_positions.py")
STEPS = "100"


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def compare(a, b):
    p = subprocess.run([sys.executable, COMPARE, a, b], capture_output=True, text=True)
    print(p.stdout, end="")
    return p.returncode


def run(tmp, name):
    cfg = lu.scenario(name, tmp)
    if cfg is None:
        return lu.skip_bologna()
    j = lambda f: os.path.join(tmp, f)  # noqa: E731
    procs = lu.Procs()
    try:
        # 1. standalone reference runs
        for tag, extra in (("a", []), ("b", []), ("seed", ["--seed", "7"])):
            p = subprocess.run([sys.executable, CLIENT, "--sumocfg", cfg, "--steps", STEPS, "--out", j(tag + ".jsonl"),
                                "--sumo-arg=--log", "--sumo-arg=" + j(tag + ".sumo.log")] + extra,
                               capture_output=True, text=True, timeout=300)
            if p.returncode != 0:
                fail("standalone run %s exited %d: %s" % (tag, p.returncode, p.stderr))
        if sum(1 for _ in open(j("a.jsonl"))) != int(STEPS):
            fail("the standalone run recorded fewer than %s steps" % STEPS)
        if compare(j("a.jsonl"), j("b.jsonl")) != 0:
            fail("two standalone runs differ")
        if compare(j("a.jsonl"), j("seed.jsonl")) == 0:
            fail("a run with --seed 7 equals the reference run")

        # 2. one server, two clients
        port = lu.free_port()
        server = procs.start(["sumo", "-c", cfg, "--remote-port", str(port), "--num-clients", "2", "--no-step-log"],
                             j("server.log"))
        clients = [procs.start([sys.executable, CLIENT, "--port", str(port), "--order", str(k), "--steps", STEPS,
                                "--out", j("client%d.jsonl" % k)], j("client%d.log" % k)) for k in (1, 2)]
        for k, c in enumerate(clients, 1):
            rc = lu.wait(c, 300, "client %d" % k)
            if rc != 0:
                fail("client %d exited %d: %s" % (k, rc, open(j("client%d.log" % k)).read()))
        rc = lu.wait(server, 60, "the server after both clients closed")
        if rc != 0:
            fail("the server exited %d: %s" % (rc, open(j("server.log")).read()))
        for k in (1, 2):
            if compare(j("a.jsonl"), j("client%d.jsonl" % k)) != 0:
                fail("client %d of the two-client server saw other positions than the standalone run" % k)

        # 3. the server goes away
        port = lu.free_port()
        server = procs.start(["sumo", "-c", cfg, "--remote-port", str(port), "--no-step-log"], j("server2.log"))
        client = procs.start([sys.executable, CLIENT, "--port", str(port), "--order", "1", "--steps", "1000000",
                              "--out", j("gone.jsonl")], j("gone.log"))
        if not lu.wait_for_lines(j("gone.jsonl"), 5, 120):
            fail("the client recorded no steps: %s" % open(j("gone.log")).read())
        os.kill(server.pid, signal.SIGKILL)
        server.wait()
        rc = lu.wait(client, 60, "the client of a killed server")
        msg = open(j("gone.log")).read()
        if rc != 3 or "went away" not in msg:
            fail("a client of a killed server must exit 3 with a message; exit %d: %s" % (rc, msg))
        print("client of a killed server: exit 3, %s" % msg.strip().splitlines()[-1])
        p = subprocess.run([sys.executable, CLIENT, "--port", str(lu.free_port()), "--retries", "2", "--steps", "5",
                            "--out", j("none.jsonl")], capture_output=True, text=True, timeout=60)
        if p.returncode != 3 or "could not connect" not in p.stderr:
            fail("a client without a server must exit 3 with a message; exit %d: %s" % (p.returncode, p.stderr))
    finally:
        procs.stop()
    print("PASS: TraCI clients on %s" % name)
    return 0


def main():
    name = sys.argv[1] if len(sys.argv) > 1 else "default"
    with tempfile.TemporaryDirectory(prefix="uabs-traci-") as tmp:
        return run(tmp, name)


if __name__ == "__main__":
    sys.exit(main())
