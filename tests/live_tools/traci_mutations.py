#!/usr/bin/env python3
"""List the commands of a traci_proxy.py log that change the simulation.

    python3 tests/live_tools/traci_mutations.py LOG.json

Mutating: load (0x01) and every set command (vehicle 0xc4 with add/remove/reroute/
changeTarget/setRoute/setColor..., route 0xc6, simulation 0xcb, vehicle type, traffic
light, lane, edge, person, poi, polygon, ...), except the GUI's (0xcc: the view only).
Prints one line per mutating command name and exits 1 if there is any, 0 if none
(2 when the log cannot be read).
"""
import json
import sys

from traci_names import TraciNames


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        with open(sys.argv[1]) as f:
            log = json.load(f)
        details = log["details"]
    except (OSError, ValueError, KeyError) as e:
        print("traci_mutations: cannot read %s: %s" % (sys.argv[1], e), file=sys.stderr)
        return 2
    names = TraciNames()
    found = []
    for key in sorted(details):
        if key != "malformed" and names.is_mutating(int(key, 16)):
            found += ["%s %s x%d" % (key, n, c) for n, c in sorted(details[key].items())]
    for line in found:
        print("traci_mutations: mutating command %s" % line)
    if found:
        print("traci_mutations: %d kinds of mutating commands in %s" % (len(found), sys.argv[1]))
        return 1
    print("traci_mutations: no mutating command in %s (%d messages)" % (sys.argv[1], log.get("messages", 0)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
