"""ctest Live.Connect.<name>: `uabs live --connect` is one TraCI client among others.

    python3 tests/live/test_live_connect.py UABS default|bologna

A `sumo --num-clients 2` server with uabs as client 1 (through a TraCI proxy that counts
every command it sends) and a Python traci client as client 2:
- the positions client 2 reads over 3 windows of T = 60 and beyond equal those of the same
  simulation run without uabs (the Python client alone, same --seed);
- uabs never sends a load, a vehicle or route change, or any other set command
  (tests/live_tools/traci_mutations.py on the proxy's count), and it does step;
- uabs logs 3 windows and learns them;
Then SIGTERM of uabs mid-run: uabs exits 0 after closing its connection (cause "stopped"),
and the other client keeps stepping the server to its own end.
Exit 77 (skipped) for bologna when the scenario is absent.
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

import live_test_util as t

lu = t.lu
CLIENT = os.path.join(t.TOOLS, "traci_client.py")
SEED = "42"


def server(procs, cfg, tmp, tag):
    port = lu.free_port()
    s = procs.start(["sumo", "-c", cfg, "--remote-port", str(port), "--num-clients", "2", "--seed", SEED,
                     "--no-step-log"], os.path.join(tmp, tag + ".sumo"))
    return s, port


def main():
    uabs, name = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        cfg = lu.scenario(name, tmp)
        if cfg is None:
            return lu.skip_bologna()
        rate = "0.3" if name == "default" else "0.05"
        j = lambda f: os.path.join(tmp, f)  # noqa: E731
        steps = 240  # uabs: 3 x 60, then it leaves; the other client goes on alone
        subprocess.run([t.PY, CLIENT, "--sumocfg", cfg, "--seed", SEED, "--steps", str(steps), "--out", j("ref.jsonl")],
                       check=True, capture_output=True, timeout=600)
        procs = lu.Procs()
        try:
            srv, port = server(procs, cfg, tmp, "a")
            listen = lu.free_port()
            proxy = procs.start([t.PY, os.path.join(t.TOOLS, "traci_proxy.py"), "--listen", str(listen), "--to",
                                 "localhost:%d" % port, "--log", j("proxy.json")], j("proxy.log"))
            # uabs starts with the server: it waits for it to listen (--connect-timeout)
            live = procs.start(t.live_cmd(uabs, j("state"), "--connect", "localhost:%d" % listen, "--connect-timeout", "60",
                                          "--client-order", "1",
                                          "--windows", "3", *t.quick(60, 3, rate)), j("live.log"))
            other = procs.start([t.PY, CLIENT, "--port", str(port), "--order", "2", "--steps", str(steps),
                                 "--out", j("other.jsonl")], j("other.log"))
            if lu.wait(live, 600, "uabs live") != 0:
                t.fail("uabs live exited non-zero:\n" + open(j("live.log")).read()[-3000:])
            if lu.wait(other, 600, "the other client") != 0:
                t.fail("the other client failed:\n" + open(j("other.log")).read())
            lu.wait(proxy, 60, "the proxy")
            lu.wait(srv, 60, "the server")
            if subprocess.run([t.PY, os.path.join(t.TOOLS, "compare_positions.py"), j("ref.jsonl"), j("other.jsonl")]).returncode:
                t.fail("the other client's positions differ from the same simulation without uabs")
            m = subprocess.run([t.PY, os.path.join(t.TOOLS, "traci_mutations.py"), j("proxy.json")], capture_output=True, text=True)
            print(m.stdout, end="")
            if m.returncode != 0:
                t.fail("uabs sent commands that change the simulation")
            names = json.load(open(j("proxy.json")))["names"]
            if names.get("simulationStep", 0) < 180 or names.get("setOrder") != 1:
                t.fail("uabs through the proxy: %s" % names)
            tasks = t.lines(os.path.join(j("state"), "live", "tasks.jsonl"))
            windows = t.lines(os.path.join(j("state"), "live", "windows.jsonl"))
            if len(windows) != 3 or [k["window"] for k in tasks] != [0, 1, 2]:
                t.fail("connect mode: %d windows, tasks %s" % (len(windows), [k.get("window") for k in tasks]))
            print("connect: positions equal, %d steps and no mutation from uabs, 3 windows learned" % names["simulationStep"])

            # SIGTERM: uabs closes its connection; the other client steps on to its end.
            srv, port = server(procs, cfg, tmp, "b")
            live = procs.start(t.live_cmd(uabs, j("state2"), "--connect", "localhost:%d" % port, "--connect-timeout", "60",
                                          "--client-order", "1",
                                          *t.quick(60, 3, rate)), j("live2.log"))
            other = procs.start([t.PY, CLIENT, "--port", str(port), "--order", "2", "--steps", "400",
                                 "--out", j("other2.jsonl")], j("other2.log"))
            if not lu.wait_for_lines(os.path.join(j("state2"), "live", "windows.jsonl"), 1, 300):
                t.fail("no window flown in connect mode:\n" + open(j("live2.log")).read()[-3000:])
            os.kill(live.pid, signal.SIGTERM)
            if lu.wait(live, 120, "uabs live after SIGTERM") != 0:
                t.fail("uabs must exit 0 on SIGTERM:\n" + open(j("live2.log")).read()[-3000:])
            if lu.wait(other, 600, "the other client") != 0:
                t.fail("the other client did not reach its end after uabs left:\n" + open(j("other2.log")).read())
            got = t.lines(j("other2.jsonl"))
            end = t.lines(os.path.join(j("state2"), "live", "run.jsonl"))[-1]
            if len(got) < 400 or end.get("cause") != "stopped":
                t.fail("after SIGTERM: the other client stepped %d of 400; uabs end %s" % (len(got), end))
            lu.wait(srv, 60, "the server")
            print("SIGTERM: uabs exit 0 (stopped), the other client stepped the server to its end")
        finally:
            procs.stop()
    print("PASS: live connect on %s" % name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
