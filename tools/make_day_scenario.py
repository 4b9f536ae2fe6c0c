#!/usr/bin/env python3
"""Make a day-long SUMO scenario from a scenario's own (usually one-hour) demand.

    python3 tools/make_day_scenario.py SCENARIO.sumocfg --out DIR [--hours 24]
        [--profile default|flat|FILE] [--seed S] [--scale X] [--start-hour H] [--period P]

Writes DIR/day.sumocfg and DIR/day.rou.xml. The demand of SCENARIO (every vehicle, trip,
flow, person of its route-files, plain or gzip) is repeated once per hour h = 0..hours-1:
ids get the suffix "#h<h>" (named routes and route distributions too, and the references
to them), departures (and stop until/arrival times, flow begin/end) are shifted by
h * P, where P is the demand's period: the span of its departures (and flow ends) rounded
up to a whole minute (3600 s for both bundled scenarios; --period overrides it). Each copy
is thinned or duplicated by the factor f = profile[(start-hour + h) % len(profile)] * scale: a vehicle
is written floor(f) times plus once more with probability frac(f) (copies after the first
get ".<c>" after the suffix), sampled with a random stream seeded by (seed, h), so every
hour differs and the same seed gives byte-identical files; flows get their rate scaled.
Departures are sorted. vTypes (and vType distributions) are written once. The net and the
additional files are referenced by absolute path (not copied); additionals that write
outputs (detectors, edgeData/laneData, anything with a file/output attribute) are left
out with a printed note (a file that mixes them with other elements is written filtered
into DIR). No output option of the original configuration is kept.

Profiles: "default" = DEFAULT_PROFILE below (24 hourly factors in [0.2, 1.0]: night low,
morning peak at 8 h, evening peak at 17 h), "flat" = 1.0 every hour, or a FILE of numbers
(whitespace or comma separated, "#" comments), one per hour, used cyclically.
See docs/day_scenario.md.
"""
import argparse
import copy
import gzip
import math
import os
import random
import sys
import xml.etree.ElementTree as ET

# Hour of day -> demand factor (1.0 = the scenario's own hour of demand).
DEFAULT_PROFILE = [0.25, 0.20, 0.20, 0.20, 0.25, 0.35, 0.60, 0.90, 1.00, 0.85, 0.70, 0.70,
                   0.75, 0.70, 0.70, 0.75, 0.90, 1.00, 0.95, 0.75, 0.55, 0.45, 0.35, 0.30]

DEMAND = {"vehicle", "trip", "flow", "person", "personFlow", "container", "containerFlow"}
TYPES = {"vType", "vTypeDistribution"}
NAMED_ROUTES = {"route", "routeDistribution"}
OUTPUT_TAGS = {"e1Detector", "inductionLoop", "instantInductionLoop", "e2Detector", "laneAreaDetector",
               "e3Detector", "entryExitDetector", "edgeData", "laneData", "meanData", "routeProbe",
               "vTypeProbe", "edgeEmissions", "laneEmissions", "edgeNoise", "laneNoise"}
TIME_ATTRS = ("until", "arrival", "started", "ended")
SUFFIX_REF_ATTRS = ("route",)  # references to named routes / route distributions


def open_xml(path):
    with open(path, "rb") as f:
        gz = f.read(2) == b"\x1f\x8b"
    return gzip.open(path, "rb") if gz else open(path, "rb")


def fmt(t):
    s = "%.2f" % t
    return s.rstrip("0").rstrip(".") if "." in s else s


def num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def load_profile(spec):
    if spec == "default":
        return list(DEFAULT_PROFILE)
    if spec == "flat":
        return [1.0] * 24
    vals = []
    with open(spec) as f:
        for line in f:
            vals += [float(x) for x in line.split("#")[0].replace(",", " ").split()]
    if not vals or min(vals) < 0:
        sys.exit("make_day_scenario: profile %s needs at least one factor, none negative" % spec)
    return vals


def read_cfg(path):
    """{option name: (section, value)} of a .sumocfg (sectioned or flat)."""
    opts = {}
    for child in ET.parse(path).getroot():
        items = list(child) if len(child) else [child]
        for o in items:
            if "value" in o.attrib:
                opts[o.tag] = (child.tag if len(child) else "", o.get("value"))
    return opts


def split_files(value, base):
    return [os.path.abspath(os.path.join(base, p.strip())) for p in value.split(",") if p.strip()]


def is_output(el):
    return el.tag in OUTPUT_TAGS or any(a in el.attrib for a in ("file", "output", "dest"))


def filter_additionals(files, out_dir):
    kept = []
    for path in files:
        root = ET.parse(open_xml(path)).getroot()
        outs = [el for el in root if is_output(el)]
        if not outs:
            kept.append(path)
            continue
        if len(outs) == len(root):
            print("make_day_scenario: note: left out %s (%d output-writing elements: %s)"
                  % (path, len(outs), ", ".join(sorted({e.tag for e in outs}))))
            continue
        for el in outs:
            root.remove(el)
        name = os.path.join(out_dir, "filtered_" + os.path.basename(path).replace(".gz", ""))
        ET.ElementTree(root).write(name, encoding="UTF-8", xml_declaration=True)
        print("make_day_scenario: note: %s without its %d output-writing elements written as %s"
              % (path, len(outs), name))
        kept.append(os.path.abspath(name))
    return kept


def shift_times(el, dt):
    for sub in el.iter():
        for a in TIME_ATTRS:
            v = num(sub.get(a))
            if v is not None and sub is not el:
                sub.set(a, fmt(v + dt))


def start_time(el):
    v = num(el.get("depart", el.get("begin")))
    return 0.0 if v is None else v


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sumocfg")
    ap.add_argument("--out", required=True)
    ap.add_argument("--hours", type=int, default=24)
    ap.add_argument("--profile", default="default")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--scale", type=float, default=1.0)
    ap.add_argument("--start-hour", type=int, default=0, help="hour of day of the first copy (profile index)")
    ap.add_argument("--period", type=float, default=None, help="seconds between copies (default: measured)")
    a = ap.parse_args(argv)
    if a.hours < 1 or a.scale < 0:
        ap.error("--hours must be >= 1 and --scale >= 0")
    profile = load_profile(a.profile)
    cfg = os.path.abspath(a.sumocfg)
    base = os.path.dirname(cfg)
    opts = read_cfg(cfg)
    if "net-file" not in opts or "route-files" not in opts:
        sys.exit("make_day_scenario: %s names no net-file or no route-files" % cfg)
    os.makedirs(a.out, exist_ok=True)

    types, routes, demand, seen_types = [], [], [], set()
    for path in split_files(opts["route-files"][1], base):
        for el in ET.parse(open_xml(path)).getroot():
            if el.tag in TYPES:
                if el.get("id") not in seen_types:
                    seen_types.add(el.get("id"))
                    types.append(el)
            elif el.tag in NAMED_ROUTES:
                routes.append(el)
            elif el.tag in DEMAND:
                demand.append(el)
            elif el.tag == "interval":  # old-style <interval begin end> holding flows
                demand += [f for f in el if f.tag in DEMAND]
            else:
                print("make_day_scenario: note: ignored <%s> in %s" % (el.tag, path))
    if not demand:
        sys.exit("make_day_scenario: no vehicles/trips/flows in the route files of %s" % cfg)
    starts = [start_time(el) for el in demand]
    ends = starts + [num(el.get("end")) for el in demand if num(el.get("end")) is not None]  # flows
    period = a.period or max(60.0, math.ceil((max(ends) - min(starts)) / 60.0) * 60.0)
    flows = sum(1 for el in demand if el.tag.endswith("Flow") or el.tag == "flow")
    route_ids = {r.get("id") for r in routes}

    def suffixed(el, tag_suffix):
        """Deep copy of el with ids of the element / nested routes and route refs suffixed."""
        c = copy.deepcopy(el)
        for sub in c.iter():
            if sub is c or sub.tag in NAMED_ROUTES:
                if sub.get("id") is not None:
                    sub.set("id", sub.get("id") + tag_suffix)
            for attr in SUFFIX_REF_ATTRS + ("refId",):
                if sub.get(attr) in route_ids:
                    sub.set(attr, sub.get(attr) + tag_suffix)
        return c

    out_routes, items, per_hour = [], [], []
    for h in range(a.hours):
        dt = h * period
        sfx = "#h%d" % h
        f = profile[(a.start_hour + h) % len(profile)] * a.scale
        rng = random.Random("uabs-day:%d:%d" % (a.seed, h))
        for r in routes:
            c = suffixed(r, sfx)
            shift_times(c, dt)
            out_routes.append(c)
        count = 0
        for i, el in enumerate(demand):
            if el.tag in ("flow", "personFlow", "containerFlow"):
                if f <= 0:
                    continue
                c = suffixed(el, sfx)
                for t in ("begin", "end"):
                    if num(c.get(t)) is not None:
                        c.set(t, fmt(num(c.get(t)) + dt))
                scaled = {"vehsPerHour": lambda v: fmt(v * f), "perHour": lambda v: fmt(v * f),
                          "probability": lambda v: fmt(min(1.0, v * f)), "period": lambda v: fmt(v / f),
                          "number": lambda v: str(round(v * f))}
                for attr, op in scaled.items():
                    if num(c.get(attr)) is not None:
                        c.set(attr, op(num(c.get(attr))))
                shift_times(c, dt)
                items.append((start_time(c), h, i, 0, c))
                continue
            copies = int(math.floor(f)) + (1 if rng.random() < f - math.floor(f) else 0)
            for k in range(copies):
                c = suffixed(el, sfx + ("" if k == 0 else ".%d" % k))
                d = num(c.get("depart"))
                if d is not None:
                    c.set("depart", fmt(d + dt))
                shift_times(c, dt)
                items.append((d + dt if d is not None else dt, h, i, k, c))
                count += 1
        per_hour.append(count)
    items.sort(key=lambda x: x[:4])

    rou = os.path.join(a.out, "day.rou.xml")
    with open(rou, "wb") as f:
        f.write(b'<?xml version="1.0" encoding="UTF-8"?>\n')
        f.write(("<!-- made by tools/make_day_scenario.py from %s: hours=%d period=%s profile=%s seed=%d "
                 "scale=%s start-hour=%d -->\n<routes>\n" % (os.path.basename(cfg), a.hours, fmt(period),
                 os.path.basename(a.profile), a.seed, fmt(a.scale), a.start_hour)).encode())
        for el in types + out_routes + [it[4] for it in items]:
            el.tail = None
            f.write(b"    " + ET.tostring(el, encoding="UTF-8", xml_declaration=False).strip() + b"\n")
        f.write(b"</routes>\n")

    adds = filter_additionals(split_files(opts["additional-files"][1], base), a.out) \
        if "additional-files" in opts else []
    dropped_out = sorted(k for k, (sec, _) in opts.items()
                         if sec == "output" or k.endswith("output") or k in ("log", "message-log", "error-log"))
    skip = {"net-file", "route-files", "additional-files", "begin", "end", "configuration-file"}
    root = ET.Element("configuration")
    sections = {}

    def put(section, name, value):
        if section not in sections:
            sections[section] = ET.SubElement(root, section)
        ET.SubElement(sections[section], name, value=value)

    put("input", "net-file", os.path.abspath(os.path.join(base, opts["net-file"][1])))
    put("input", "route-files", "day.rou.xml")
    if adds:
        put("input", "additional-files", ",".join(adds))
    put("time", "begin", "0")
    put("time", "end", fmt(a.hours * period))
    for name, (sec, value) in opts.items():
        if name in skip or name in dropped_out:
            continue
        if sec == "input":
            print("make_day_scenario: note: left out input option %s=%s" % (name, value))
            continue
        put(sec or "processing", name, value)
    ET.indent(root)
    ET.ElementTree(root).write(os.path.join(a.out, "day.sumocfg"), encoding="UTF-8", xml_declaration=True)
    if dropped_out:
        print("make_day_scenario: note: left out the output options %s" % ", ".join(dropped_out))
    print("make_day_scenario: %s -> %s: %d hours x %s s, vehicles per hour %s, total %d%s"
          % (cfg, os.path.join(a.out, "day.sumocfg"), a.hours, fmt(period),
             " ".join(map(str, per_hour)), sum(per_hour), " (plus %d flows per hour)" % flows if flows else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
