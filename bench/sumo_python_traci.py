#!/usr/bin/env python3
"""The episode loop a user would otherwise write in Python with SUMO's traci, for the
benchmark (bench/sumo_bench.sh): start sumo, step `steps` times, read every vehicle's
position each step, close.

    sumo_python_traci.py getters|subscriptions STEPS -- SUMO_ARGS...

Prints, as its last line, "<mode> <wall s> <cpu s> <vehicle-steps> <steps-only wall s>":
the whole run (traci.start included: it launches sumo and, as SUMO 1.15's traci does when
the server is not listening yet, waits 1 s before retrying the connection), its CPU time
(this process and the sumo server, user + system), and the steps alone.
"""
import os
import sys
import time

sys.path.append(os.path.join(os.environ.get("SUMO_HOME", "/usr/share/sumo"), "tools"))
import traci  # noqa: E402
import traci.constants as tc  # noqa: E402


def main():
    mode, steps = sys.argv[1], int(sys.argv[2])
    args = sys.argv[sys.argv.index("--") + 1:]
    c0 = os.times()
    t0 = time.perf_counter()
    traci.start(["sumo"] + args)
    t1 = time.perf_counter()
    n = 0
    if mode == "getters":
        for _ in range(steps):
            traci.simulationStep()
            for v in traci.vehicle.getIDList():
                x, y = traci.vehicle.getPosition(v)
                n += 1
    elif mode == "subscriptions":
        for _ in range(steps):
            traci.simulationStep()
            for v in traci.simulation.getDepartedIDList():
                traci.vehicle.subscribe(v, [tc.VAR_POSITION])
            for v, r in traci.vehicle.getAllSubscriptionResults().items():
                x, y = r[tc.VAR_POSITION]
                n += 1
    else:
        raise SystemExit("mode must be getters or subscriptions")
    t2 = time.perf_counter()
    traci.close(wait=True)
    t3 = time.perf_counter()
    c1 = os.times()
    cpu = sum(c1[k] - c0[k] for k in range(4))  # user, system, children's user, children's system
    print(mode, f"{t3 - t0:.5f}", f"{cpu:.5f}", n, f"{t2 - t1:.5f}", flush=True)


if __name__ == "__main__":
    main()
