#!/usr/bin/env python3
"""A second TraCI client of a shared SUMO server: it steps the simulation next to uabs live.

    sumo -c SCENARIO.sumocfg --remote-port 8813 --num-clients 2 &
    python3 tools/cosim_client.py --host localhost --port 8813 --order 1 &
    uabs live --state S --connect localhost:8813 --client-order 2

It stands for the other program of a co-simulation (a network simulator, a signal
controller): it joins the server with SUMO's own Python client ($SUMO_HOME/tools/traci),
sets its client order (traci.setOrder) and calls simulationStep until the simulation ends
(no vehicle left or expected, or SUMO's --end), or for --steps steps. It only reads
(vehicle ids), so it changes nothing in the traffic. docker/compose.yaml runs it as the
service cosim-client (docs/docker.md).

Prints one line every --report steps and a last line "cosim_client: done: ..."; exit 0 when
it stepped to the end (or --steps), 3 when the server cannot be reached (--retries
attempts, 1 s apart) or goes away before, 2 on bad arguments.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.environ.get("SUMO_HOME", "/usr/share/sumo"), "tools"))
import traci  # noqa: E402
from traci.exceptions import FatalTraCIError, TraCIException  # noqa: E402


def arguments():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--host", default="localhost", help="the SUMO server's host (compose: sumo)")
    ap.add_argument("--port", type=int, default=8813, help="its --remote-port")
    ap.add_argument("--order", type=int, default=1, help="this client's order in every step")
    ap.add_argument("--steps", type=int, default=0, help="stop after this many steps (0 = the end)")
    ap.add_argument("--retries", type=int, default=60, help="connection attempts, 1 s apart")
    ap.add_argument("--report", type=int, default=300, help="a progress line every this many steps")
    a = ap.parse_args()
    if a.steps < 0 or a.report < 1 or a.order < 1 or a.retries < 1:
        ap.error("--steps must be >= 0, --report, --order and --retries >= 1")
    return a


def at_end(steps_done, a):
    if a.steps and steps_done >= a.steps:
        return True
    end = traci.simulation.getEndTime()
    if end >= 0 and traci.simulation.getTime() >= end:
        return True
    return traci.simulation.getMinExpectedNumber() == 0


def main():
    a = arguments()
    where = "the SUMO server at %s:%d" % (a.host, a.port)
    done, seen, peak = 0, set(), 0
    try:
        traci.init(port=a.port, host=a.host, numRetries=a.retries)
    except (FatalTraCIError, TraCIException, ConnectionError, OSError) as e:
        print("cosim_client: could not connect to %s (%s: %s)" % (where, type(e).__name__, e), file=sys.stderr)
        return 3
    try:
        traci.setOrder(a.order)
        print("cosim_client: joined %s as client %d" % (where, a.order), flush=True)
        while not at_end(done, a):
            traci.simulationStep()
            done += 1
            ids = traci.vehicle.getIDList()
            seen.update(ids)
            peak = max(peak, len(ids))
            if done % a.report == 0:
                print("cosim_client: t = %.0f s, %d vehicles now, %d seen"
                      % (traci.simulation.getTime(), len(ids), len(seen)), flush=True)
        t = traci.simulation.getTime()
        traci.close()
    except (FatalTraCIError, TraCIException, ConnectionError, OSError) as e:
        print("cosim_client: %s went away after %d steps (%s: %s)" % (where, done, type(e).__name__, e),
              file=sys.stderr)
        try:
            traci.close(wait=False)
        except Exception:  # noqa: BLE001 - the connection is gone already
            pass
        return 3
    print("cosim_client: done: %d steps as client %d, to t = %.0f s, %d vehicles seen, at most %d at once"
          % (done, a.order, t, len(seen), peak), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
