"""ctest Live.Fleet.<name>: `uabs live` flies a fleet of three UABS over a real SUMO run.

    python3 tests/live/test_live_fleet.py UABS default|bologna

For each backend (embedded libsumo, and a `sumo` server over TraCI), 3 windows of T = 60
with fleet.size = 3 (synchronous learner), then a restart for 1 more window:
- every windows.jsonl line carries three UABS ("uabs", fleet_size 3); the fleet's packets
  are the sum of its UABS's; no two UABS are closer than fleet.min_separation at any
  window's start or end; each UABS starts a window where it ended the last one (the
  restart included);
- the deployed fleet's replay on the window's trace collects exactly the live packets, UABS
  by UABS (the replay is the traffic that happened); every learner learned every window;
- the two backends fly the same windows: equal packets per UABS (the same traffic, seeds
  and policies).
Exit 77 (skipped) for bologna when the scenario is absent.
"""
import math
import os
import sys
import tempfile

import live_test_util as t

U = 3
SEPARATION = 150.0


def check_fleet(windows, tasks, backend):
    for w in windows:
        if w.get("fleet_size") != U or len(w.get("uabs", [])) != U:
            t.fail("%s window %s: not a fleet of %d: %s" % (backend, w["window"], U, w.get("uabs")))
        total = sum(u["packets"] for u in w["uabs"])
        if abs(total - w["packets"]) > 1e-9:
            t.fail("%s window %d: fleet packets %s, sum of its UABS %s" % (backend, w["window"], w["packets"], total))
        for key in ("start", "end_position"):
            for a in range(U):
                for b in range(a + 1, U):
                    pa, pb = w["uabs"][a][key], w["uabs"][b][key]
                    if math.dist(pa, pb) < SEPARATION - 1e-6:
                        t.fail("%s window %d: UABS %d and %d %.1f m apart at %s" % (backend, w["window"], a, b,
                                                                                    math.dist(pa, pb), key))
    for a, b in zip(windows, windows[1:]):
        if [u["start"] for u in b["uabs"]] != [u["end_position"] for u in a["uabs"]]:
            t.fail("%s: window %d does not start where window %d ended" % (backend, b["window"], a["window"]))
    for w, k in zip(windows, tasks):
        deployed = k["methods"]["comps"]
        if k["live_packets"] != w["packets"] or deployed["packets"] != w["packets"]:
            t.fail("%s window %d: live %s, replay %s" % (backend, w["window"], w["packets"], deployed["packets"]))
        if deployed["uabs"] != [u["packets"] for u in w["uabs"]]:
            t.fail("%s window %d: per-UABS replay %s, live %s" % (backend, w["window"], deployed["uabs"],
                                                               [u["packets"] for u in w["uabs"]]))
        for m in ("comps", "transfer", "conventional"):
            if "learned" not in k["methods"][m]:
                t.fail("%s window %d: %s did not learn" % (backend, w["window"], m))


def fly(uabs, cfg, rate, state, backend, windows):
    fleet = ["fleet.size=%d" % U, "fleet.min_separation=%g" % SEPARATION, "live.synchronous=true",
             "live.shadows=[\"transfer\", \"conventional\", \"greedy\", \"hover\"]"]
    t.run_live(uabs, state, "--sumocfg", cfg, "--backend", backend, "--windows", str(windows),
               *t.quick(60, 3, rate, fleet))


def main():
    uabs, name, cfg, rate = t.launch_args(sys.argv)
    flown = {}
    with tempfile.TemporaryDirectory() as tmp:
        for backend in ("embedded", "traci"):
            state = os.path.join(tmp, backend)
            fly(uabs, cfg, rate, state, backend, 3)
            fly(uabs, cfg, rate, state, backend, 1)  # a restart: the fleet flies on
            windows = t.lines(os.path.join(state, "live", "windows.jsonl"))
            tasks = [k for k in t.lines(os.path.join(state, "live", "tasks.jsonl")) if not k.get("skipped")]
            if [w["window"] for w in windows] != [0, 1, 2, 3] or [k["window"] for k in tasks] != [0, 1, 2, 3]:
                t.fail("%s: windows %s, tasks %s" % (backend, [w["window"] for w in windows], [k["window"] for k in tasks]))
            check_fleet(windows, tasks, backend)
            flown[backend] = [[u["packets"] for u in w["uabs"]] for w in windows]
            print("%s: fleet packets per window %s" % (backend, [w["packets"] for w in windows]))
    if flown["embedded"] != flown["traci"]:
        t.fail("embedded and TraCI flew different windows: %s vs %s" % (flown["embedded"], flown["traci"]))
    print("PASS: a fleet of %d over %s, embedded and TraCI" % (U, name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
