#!/usr/bin/env python3
"""ctest LiveTools.TraciProxy.<name>: traci_proxy.py counts what a client sends to SUMO.

    python3 tests/live_tools/test_traci_proxy.py default|bologna

- the decoder, fed byte by byte, counts short and long (0 + 4-byte length) commands;
- traci_client.py through the proxy for 50 steps: the positions equal a standalone run's,
  the log counts 50 (or 51) simulationStep and exactly one setOrder, traci_mutations.py
  finds no mutation (exit 0);
- mutating_client.py (traci.route.add, traci.vehicle.add, traci.load) through the proxy:
  traci_mutations.py reports vehicle.add, route.add and load and exits 1;
- a proxy stopped with SIGTERM mid-run still writes its log.
Exit 77 (skipped) for bologna when the scenario is absent.
"""
import json
import os
import signal
import struct
import subprocess
import sys
import tempfile

import live_util as lu
from traci_proxy import Decoder

PY = sys.executable
TOOLS = {n: os.path.join(lu.HERE, n + ".py") for n in
         ("traci_client", "traci_proxy", "traci_mutations", "mutating_client", "compare_positions")}


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def decoder_check():
    short = bytes([1 + 1 + 1, 0x03, 0])               # odd short command: length 3, setOrder-like
    step = bytes([1 + 1 + 8, 0x02]) + struct.pack(">d", 0.0)
    content = bytes([0x85]) + b"x" * 300               # a vehicle.add longer than 255 bytes
    long_cmd = b"\x00" + struct.pack(">I", 1 + 4 + 1 + len(content)) + bytes([0xc4]) + content
    body = short + step + long_cmd
    msg = struct.pack(">I", 4 + len(body)) + body
    d = Decoder()
    for b in msg + msg[:7]:  # two messages' worth, the second incomplete
        d.feed(bytes([b]))
    if d.messages != 1 or d.commands != {"0x03": 1, "0x02": 1, "0xc4": 1} or d.by_name.get("vehicle.add") != 1:
        fail("decoder: %d messages, %s, %s" % (d.messages, d.commands, d.by_name))
    print("decoder: short and long commands counted, split input reassembled")


def serve(procs, cfg, tmp, tag):
    port, listen = lu.free_port(), lu.free_port()
    server = procs.start(["sumo", "-c", cfg, "--remote-port", str(port), "--no-step-log"], os.path.join(tmp, tag + ".sumo"))
    proxy = procs.start([PY, TOOLS["traci_proxy"], "--listen", str(listen), "--to", "localhost:%d" % port,
                         "--log", os.path.join(tmp, tag + ".json")], os.path.join(tmp, tag + ".proxy"))
    return server, proxy, listen


def mutations(log):
    p = subprocess.run([PY, TOOLS["traci_mutations"], log], capture_output=True, text=True)
    print(p.stdout, end="")
    return p.returncode, p.stdout


def run(tmp, name):
    cfg = lu.scenario(name, tmp)
    if cfg is None:
        return lu.skip_bologna()
    decoder_check()
    j = lambda f: os.path.join(tmp, f)  # noqa: E731
    procs = lu.Procs()
    try:
        # a read-only client through the proxy
        subprocess.run([PY, TOOLS["traci_client"], "--sumocfg", cfg, "--steps", "50", "--out", j("ref.jsonl")],
                       check=True, capture_output=True, timeout=300)
        server, proxy, listen = serve(procs, cfg, tmp, "ro")
        rc = subprocess.run([PY, TOOLS["traci_client"], "--port", str(listen), "--steps", "50", "--out",
                             j("ro.jsonl")], timeout=300).returncode
        if rc != 0:
            fail("traci_client through the proxy exited %d" % rc)
        if lu.wait(proxy, 60, "the proxy") != 0 or lu.wait(server, 60, "the server") != 0:
            fail("proxy or server failed: %s" % open(j("ro.proxy")).read())
        if subprocess.run([PY, TOOLS["compare_positions"], j("ref.jsonl"), j("ro.jsonl")]).returncode != 0:
            fail("the positions through the proxy differ from a standalone run")
        log = json.load(open(j("ro.json")))
        steps, order = log["names"].get("simulationStep", 0), log["names"].get("setOrder", 0)
        if steps not in (50, 51) or order != 1 or log["commands"].get("0x03") != 1 or not log["complete"]:
            fail("read-only client: %d simulationStep, %d setOrder, complete=%s" % (steps, order, log["complete"]))
        rc, _ = mutations(j("ro.json"))
        if rc != 0:
            fail("traci_mutations found mutations of a read-only client (exit %d)" % rc)

        # a mutating client
        server, proxy, listen = serve(procs, cfg, tmp, "mut")
        rc = subprocess.run([PY, TOOLS["mutating_client"], "--port", str(listen), "--sumocfg", cfg], timeout=300).returncode
        if rc != 0:
            fail("mutating_client exited %d" % rc)
        lu.wait(proxy, 60, "the proxy")
        lu.wait(server, 60, "the server")
        rc, out = mutations(j("mut.json"))
        missing = [n for n in ("vehicle.add", "route.add", "0x01 load") if n not in out]
        if rc != 1 or missing:
            fail("traci_mutations must exit 1 and name the mutations: exit %d, missing %s" % (rc, missing))

        # SIGTERM flushes the log
        server, proxy, listen = serve(procs, cfg, tmp, "term")
        client = procs.start([PY, TOOLS["traci_client"], "--port", str(listen), "--steps", "1000000",
                              "--out", j("term.jsonl")], j("term.client"))
        if not lu.wait_for_lines(j("term.jsonl"), 5, 120):
            fail("no steps through the proxy: %s" % open(j("term.client")).read())
        os.kill(proxy.pid, signal.SIGTERM)
        lu.wait(proxy, 30, "the proxy after SIGTERM")
        if lu.wait(client, 60, "the client of a stopped proxy") != 3:
            fail("the client of a stopped proxy must exit 3")
        if not os.path.exists(j("term.json")) or json.load(open(j("term.json")))["names"].get("simulationStep", 0) < 5:
            fail("a proxy stopped with SIGTERM must write its log")
        print("proxy stopped with SIGTERM: log written, client exit 3")
    finally:
        procs.stop()
    print("PASS: TraCI proxy on %s" % name)
    return 0


def main():
    name = sys.argv[1] if len(sys.argv) > 1 else "default"
    with tempfile.TemporaryDirectory(prefix="uabs-proxy-") as tmp:
        return run(tmp, name)


if __name__ == "__main__":
    sys.exit(main())
