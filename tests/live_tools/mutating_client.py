#!/usr/bin/env python3
"""A TraCI client that changes the simulation (for the proxy test of traci_mutations.py).

    python3 tests/live_tools/mutating_client.py --port P --sumocfg CFG [--edge EDGE]

Connects to the server at P (order 1), adds a route (traci.route.add) on EDGE and a vehicle
on it (traci.vehicle.add), steps, reloads the simulation from CFG (traci.load), steps again
and closes. Exit 0 when all of it was accepted.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.environ.get("SUMO_HOME", "/usr/share/sumo"), "tools"))
import traci  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--port", type=int, required=True)
    ap.add_argument("--sumocfg", required=True)
    ap.add_argument("--edge", help="edge of the added route (default: the first edge of the net)")
    a = ap.parse_args()
    traci.init(port=a.port)
    traci.setOrder(1)
    edge = a.edge or [e for e in traci.edge.getIDList() if not e.startswith(":")][0]
    traci.route.add("uabs_probe_route", [edge])
    traci.vehicle.add("uabs_probe", "uabs_probe_route")
    traci.simulationStep()
    traci.load(["-c", a.sumocfg, "--no-step-log"])
    traci.simulationStep()
    traci.close()
    print("mutating_client: added a route and a vehicle on %s, reloaded %s" % (edge, a.sumocfg))
    return 0


if __name__ == "__main__":
    sys.exit(main())
