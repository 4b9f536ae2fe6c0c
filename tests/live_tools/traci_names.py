"""Names of TraCI command ids and of the variables of get/set commands, read from SUMO's
python client (/usr/share/sumo/tools/traci: constants.py and the domain modules), so that
they follow the installed SUMO.

    name = TraciNames().name(command_id, content)   # e.g. "simulationStep", "vehicle.add"

- plain commands: getVersion 0x00, load 0x01, simulationStep 0x02, setOrder 0x03, close 0x7f, ...
- the GET/SET families of each domain (vehicle 0xa4/0xc4, route 0xa6/0xc6, simulation
  0xab/0xcb, poi, polygon, gui, ...): "<domain>.<method>" where method is the traci method
  that sends this variable (first content byte): vehicle.add (ADD_FULL, and the old ADD),
  vehicle.remove, vehicle.changeTarget, vehicle.setRoute, vehicle.rerouteTraveltime,
  vehicle.setColor, route.add, vehicle.getPosition, simulation.getTime, ...; an unknown
  variable gives "<domain>.get_0xNN" / "<domain>.set_0xNN";
- subscriptions: "<domain>.subscribe", "<domain>.subscribeContext".
"""
import glob
import os
import re
import sys

TRACI_DIR = os.path.join(os.environ.get("SUMO_HOME", "/usr/share/sumo"), "tools", "traci")
sys.path.insert(0, os.path.dirname(TRACI_DIR))
from traci import constants as tc  # noqa: E402

PLAIN = {tc.CMD_GETVERSION: "getVersion", tc.CMD_LOAD: "load", tc.CMD_SIMSTEP: "simulationStep",
         tc.CMD_SETORDER: "setOrder", tc.CMD_CLOSE: "close",
         tc.CMD_ADD_SUBSCRIPTION_FILTER: "addSubscriptionFilter"}
# set variables no traci method of this SUMO sends any more (the old ADD of vehicles)
FALLBACK_SET = {tc.ADD: "add", tc.ADD_FULL: "add", tc.REMOVE: "remove"}
INIT = re.compile(r'__init__\(self,\s*"(\w+)",\s*tc\.(\w+),\s*tc\.(\w+),\s*tc\.(\w+),\s*tc\.\w+,\s*tc\.(\w+)')
DEF = re.compile(r"^\s*def (\w+)\(")
USE = re.compile(r"self\._(getUniversal|getCmd|setCmd)\(\s*tc\.(\w+)")


def _methods(paths):
    """{("get"|"set", variable id): method name}, first definition wins."""
    out = {}
    for path in paths:
        current = None
        with open(path) as f:
            for line in f:
                m = DEF.match(line)
                if m:
                    current = m.group(1)
                    continue
                for kind, var in USE.findall(line):
                    if current and not current.startswith("_") and hasattr(tc, var):
                        out.setdefault(("set" if kind == "setCmd" else "get", getattr(tc, var)), current)
    return out


class TraciNames:
    def __init__(self):
        self.family = {}   # command id -> (domain, kind)
        self.methods = {}  # domain -> {(kind, var): method}
        generic = os.path.join(TRACI_DIR, "domain.py")
        vtype = os.path.join(TRACI_DIR, "_vehicletype.py")
        for path in sorted(glob.glob(os.path.join(TRACI_DIR, "_*.py"))):
            text = open(path).read()
            m = INIT.search(text)
            if not m:
                continue
            dom, get, set_, sub, ctx = m.groups()
            for const, kind in ((get, "get"), (set_, "set"), (sub, "subscribe"), (ctx, "subscribeContext")):
                if hasattr(tc, const):
                    self.family[getattr(tc, const)] = (dom, kind)
            files = [path] + ([vtype] if "VTypeDomain.__init__" in text else []) + [generic]
            self.methods[dom] = _methods(files)

    def name(self, cid, content=b""):
        if cid in PLAIN:
            return PLAIN[cid]
        if cid not in self.family:
            return "cmd_0x%02x" % cid
        dom, kind = self.family[cid]
        if kind not in ("get", "set"):
            return "%s.%s" % (dom, kind)
        if not content:
            return "%s.%s" % (dom, kind)
        var = content[0]
        method = self.methods[dom].get((kind, var)) or (FALLBACK_SET.get(var) if kind == "set" else None)
        return "%s.%s" % (dom, method or "%s_0x%02x" % (kind, var))

    def is_mutating(self, cid):
        """load, and every set command but the GUI's (the view is no part of the traffic)."""
        if cid == tc.CMD_LOAD:
            return True
        return self.family.get(cid, ("", ""))[1] == "set" and self.family[cid][0] != "gui"
