#!/usr/bin/env python3
"""Record every vehicle's position, step by step, as one TraCI client of a SUMO simulation.

    # a client of a running server (sumo ... --remote-port P --num-clients N), order K:
    python3 tests/live_tools/traci_client.py --port P --order K --steps S --out FILE [--pace SECONDS]
    # a standalone reference run (launches sumo itself):
    python3 tests/live_tools/traci_client.py --sumocfg CFG --steps S --out FILE [--seed N]
        [--sumo-arg=--opt --sumo-arg=value ...]

Each of the S steps (traci.simulationStep) appends one JSON line to FILE:
{"t": simulation time, "vehicles": {id: [x, y], ...}} (keys sorted, floats exact). The
connection is closed with traci.close() at the end. --pace waits that long after each
step (a slow client, e.g. one that outlives another). Exit 0 when all S steps are recorded,
3 (with a message on stderr) when the server goes away before (it closed the connection,
was killed) or cannot be reached (--retries attempts, 1 s apart), 2 on bad arguments.
"""
import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.join(os.environ.get("SUMO_HOME", "/usr/share/sumo"), "tools"))
import traci  # noqa: E402
from traci.exceptions import FatalTraCIError, TraCIException  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--port", type=int, help="port of a running SUMO server")
    ap.add_argument("--host", default="localhost")
    ap.add_argument("--order", type=int, default=1, help="client order (traci.setOrder)")
    ap.add_argument("--retries", type=int, default=60, help="connection attempts, 1 s apart")
    ap.add_argument("--sumocfg", help="launch sumo -c CFG instead (standalone run)")
    ap.add_argument("--seed", type=int, help="--seed for the launched sumo")
    ap.add_argument("--sumo-arg", action="append", default=[], help="extra argument for the launched sumo")
    ap.add_argument("--steps", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--pace", type=float, default=0.0, help="seconds to wait after each step")
    a = ap.parse_args()
    if (a.port is None) == (a.sumocfg is None):
        ap.error("give exactly one of --port (a running server) and --sumocfg (standalone)")
    where = "sumo -c %s" % a.sumocfg if a.sumocfg else "the SUMO server at %s:%d" % (a.host, a.port)
    done = 0
    try:
        if a.sumocfg:
            cmd = ["sumo", "-c", a.sumocfg, "--no-step-log"] + (["--seed", str(a.seed)] if a.seed is not None else [])
            traci.start(cmd + a.sumo_arg)
        else:
            traci.init(port=a.port, host=a.host, numRetries=a.retries)
            traci.setOrder(a.order)
        with open(a.out, "w") as out:
            for _ in range(a.steps):
                traci.simulationStep()
                veh = {v: list(traci.vehicle.getPosition(v)) for v in traci.vehicle.getIDList()}
                out.write(json.dumps({"t": traci.simulation.getTime(), "vehicles": veh}, sort_keys=True) + "\n")
                out.flush()
                done += 1
                if a.pace > 0:
                    time.sleep(a.pace)
        traci.close()
    except (FatalTraCIError, TraCIException, ConnectionError, OSError) as e:
        print("traci_client: %s went away after %d of %d steps (%s: %s)"
              % (where, done, a.steps, type(e).__name__, e) if traci.isLoaded() or done else
              "traci_client: could not connect to %s (%s: %s)" % (where, type(e).__name__, e), file=sys.stderr)
        try:
            traci.close(wait=False)
        except Exception:  # noqa: BLE001 - the connection is gone already
            pass
        return 3
    print("traci_client: %d steps of %s recorded in %s" % (done, where, a.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
