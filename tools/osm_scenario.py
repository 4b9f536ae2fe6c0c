#!/usr/bin/env python3
"""Make a runnable SUMO scenario folder with car demand from an OpenStreetMap extract.

    python3 tools/osm_scenario.py EXTRACT.osm[.xml][.gz] --out DIR [--name NAME] [--seed 42]
        [--hours 1] [--density 6 | --period P] [--fringe-factor 5] [--vclass passenger]
        [--min-distance 300] [--timeout 1800]

Writes, into DIR (made in a temporary folder next to it, renamed into place on success):
  NAME.net.xml.gz   netconvert of the extract with the options of uabs's own OSM path
                    (src/traffic/sumo/osm.cpp, NETCONVERT_OPTIONS below), so a net made
                    here equals the one `sumo.osm_file` makes (up to the header)
  NAME.rou.xml.gz   H hours of random car trips (SUMO's randomTrips.py, fixed --seed),
                    routed by duarouter (--validate: trips without a route are dropped)
  NAME.sumocfg      the two above by relative path, 1 s steps, 0 to H x 3600 s, no outputs
  scenario.json     the resolved options, seed, SUMO version, sha256 of the extract, what
                    was made (edges, lane km, traffic lights, vehicles) and the commands
NAME defaults to the extract's file name without .gz, .xml, .osm.

The demand follows SUMO's OSM Web Wizard for cars (its passenger settings: through-traffic
("fringe") factor 5, trips of at least 300 m, departLane best, departSpeed max on the
fringe, origins weighted by lanes, loops removed) at --density departures per hour and
lane-kilometre of the net: period = 3600 / (density x lane km). The default 6 is half the
wizard's 12: 12 gridlocks the Bad Hersfeld net within the hour, 6 is the densest of 4, 6,
7, 8, 12 at which it stays in a steady state. --period P (seconds between departures)
overrides it. The measurements: docs/cluster.md, "An OSM city".

The tools' comment headers (dates, temporary paths) and the XML schema reference are
removed from the files, and gzip is written without a name or time, so the same extract,
options and seed give byte-identical files. A missing, unreadable, truncated, non-XML or
non-OSM extract, or one without roads for the vehicle class, stops with an error naming
the file (exit 1) and leaves DIR untouched.
"""
import argparse
import gzip
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zlib

SUMO_HOME = os.environ.get("SUMO_HOME") or "/usr/share/sumo"
RANDOM_TRIPS = os.path.join(SUMO_HOME, "tools", "randomTrips.py")
TOOL = "tools/osm_scenario.py"
FORMAT = 1

# The same as convertOsm in src/traffic/sumo/osm.cpp (keep the two in step), with the kept
# vehicle class from --vclass (passenger there).
NETCONVERT_OPTIONS = ["--geometry.remove", "--ramps.guess", "--junctions.join", "--tls.guess-signals",
                      "--tls.discard-simple", "--tls.join", "--remove-edges.isolated", "--no-warnings",
                      "--output.street-names", "true"]

# OSM highway classes that carry cars (netconvert's default typemap, osmNetconvert.typ.xml).
CAR_HIGHWAYS = {"motorway", "motorway_link", "trunk", "trunk_link", "primary", "primary_link", "secondary",
                "secondary_link", "tertiary", "tertiary_link", "unclassified", "residential", "living_street",
                "service", "road"}


class ScenarioError(Exception):
    pass


def parse_args(argv):
    p = argparse.ArgumentParser(prog="osm_scenario.py", description=__doc__.split("\n")[0])
    p.add_argument("extract", help="OpenStreetMap extract (.osm, .osm.xml, plain or gzip)")
    p.add_argument("--out", required=True, help="the scenario folder to write (replaced if made by this tool)")
    p.add_argument("--name", help="file name stem (default: the extract's)")
    p.add_argument("--seed", type=int, default=42, help="randomTrips.py --seed, and the .sumocfg's seed (42)")
    p.add_argument("--hours", type=float, default=1.0, help="hours of demand (1); the .sumocfg ends then")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--density", type=float, default=6.0,
                   help="departures per hour and lane-kilometre of the net (6; SUMO's OSM Web Wizard: 12)")
    g.add_argument("--period", type=float, help="seconds between departures (overrides --density)")
    p.add_argument("--fringe-factor", type=float, default=5.0,
                   help="weight of fringe edges as origins and destinations (5: through traffic)")
    p.add_argument("--vclass", default="passenger", help="the vehicle class of the net and the trips (passenger)")
    p.add_argument("--min-distance", type=float, default=300.0, help="shortest trip, straight line in m (300)")
    p.add_argument("--prefix", default="veh", help="vehicle id prefix (veh)")
    p.add_argument("--timeout", type=float, default=1800.0, help="longest run of each SUMO tool in s (1800)")
    a = p.parse_args(argv)
    if not a.hours > 0 or a.hours * 3600 > 10 * 86400:
        p.error("--hours must be in (0, 240]")
    if a.period is not None and not a.period > 0:
        p.error("--period must be positive")
    if a.period is None and not a.density > 0:
        p.error("--density must be positive")
    if a.fringe_factor < 0 or a.min_distance < 0 or a.timeout <= 0:
        p.error("--fringe-factor and --min-distance must be >= 0, --timeout > 0")
    if not re.fullmatch(r"[a-z_]+", a.vclass):
        p.error("--vclass: a SUMO vehicle class such as passenger")
    if not re.fullmatch(r"[A-Za-z0-9_.-]+", a.prefix):
        p.error("--prefix: letters, digits, _ . - only")
    return a


def default_name(path):
    base = os.path.basename(path)
    for ext in (".gz", ".xml", ".osm"):
        if base.lower().endswith(ext):
            base = base[: -len(ext)]
    base = re.sub(r"[^A-Za-z0-9_.-]", "_", base).strip(".")
    return base or "osm"


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def check_extract(path, vclass):
    """Reads the whole extract once: it must be XML with an <osm> root and ways with a
    highway tag that carries cars. Returns counts; raises ScenarioError naming the file."""
    if not os.path.exists(path):
        raise ScenarioError("%s: no such file" % path)
    if not os.path.isfile(path):
        raise ScenarioError("%s: not a file" % path)
    try:
        with open(path, "rb") as f:
            gz = f.read(2) == b"\x1f\x8b"
        stream = gzip.open(path, "rb") if gz else open(path, "rb")
    except OSError as e:
        raise ScenarioError("%s: cannot be read (%s)" % (path, e.strerror or e))
    counts = {"nodes": 0, "ways": 0, "road_ways": 0}
    root = None
    try:
        with stream:
            for event, el in ET.iterparse(stream, events=("start", "end")):
                if event == "start":
                    if root is None:
                        root = el.tag
                        if root != "osm":
                            raise ScenarioError("%s: not an OpenStreetMap file (its root element is <%s>, not <osm>)"
                                                % (path, root))
                    continue
                if el.tag == "node":
                    counts["nodes"] += 1
                elif el.tag == "way":
                    counts["ways"] += 1
                    tags = {t.get("k"): t.get("v") for t in el.iter("tag")}
                    if tags.get("highway") in CAR_HIGHWAYS and tags.get("area") != "yes":
                        counts["road_ways"] += 1
                if el.tag in ("node", "way", "relation"):
                    el.clear()
    except ET.ParseError as e:
        if root is None and "no element found" in str(e):
            raise ScenarioError("%s: empty (no XML element)" % path)
        raise ScenarioError("%s: not well-formed XML (%s)%s" % (path, e, " (truncated?)" if "unclosed" in str(e)
                                                                 or "no element found" in str(e) else ""))
    except (EOFError, zlib.error, gzip.BadGzipFile) as e:
        raise ScenarioError("%s: a broken or truncated gzip file (%s)" % (path, e))
    except OSError as e:
        raise ScenarioError("%s: cannot be read (%s)" % (path, e))
    if root is None:
        raise ScenarioError("%s: empty (no XML element)" % path)
    if counts["road_ways"] == 0 and vclass == "passenger":
        raise ScenarioError("%s: no roads for cars (%d ways, none tagged highway=motorway, primary, residential, "
                            "service or another class cars use)" % (path, counts["ways"]))
    return counts


def run(cmd, cwd, timeout, what, path):
    """Runs an argument vector (no shell); raises ScenarioError naming `path` on failure."""
    env = dict(os.environ, SUMO_HOME=SUMO_HOME)
    try:
        p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    except FileNotFoundError:
        raise ScenarioError("%s: '%s' not found (install the Debian packages sumo and sumo-tools)" % (path, cmd[0]))
    except subprocess.TimeoutExpired:
        raise ScenarioError("%s: %s did not finish within %g s (--timeout)" % (path, what, timeout))
    if p.returncode != 0:
        tail = "\n".join((p.stderr or p.stdout).strip().splitlines()[-8:])
        raise ScenarioError("%s: %s failed (exit %d):\n%s" % (path, what, p.returncode, tail))
    return p


def clean_xml(path):
    """Drops comments (the tools' headers: dates, paths, options) and the root's schema
    reference (SUMO then needs no SUMO_HOME to load the file), as make_default_scenario.sh."""
    with open(path, encoding="utf-8") as f:
        s = f.read()
    s = re.sub(r"<!--.*?-->\s*", "", s, flags=re.S)
    s = re.sub(r"\s+xmlns:xsi=\"[^\"]*\"\s+xsi:noNamespaceSchemaLocation=\"[^\"]*\"", "", s, count=1)
    return s.encode("utf-8")


def write_gz(data, path):
    with open(path, "wb") as raw:
        with gzip.GzipFile(filename="", mode="wb", fileobj=raw, compresslevel=9, mtime=0) as f:
            f.write(data)


def sumo_version():
    try:
        out = subprocess.run(["sumo", "--version"], capture_output=True, text=True, timeout=60).stdout
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    m = re.search(r"Version (\S+)", out)
    return m.group(1) if m else "unknown"


def net_facts(net_xml, vclass):
    """Edges, lane km (lanes that allow vclass, as randomTrips.py counts them), junctions,
    traffic lights and the boundary of a plain net file."""
    sys.path.insert(0, os.path.join(SUMO_HOME, "tools"))
    import sumolib  # noqa: E402 (SUMO's own, from SUMO_HOME)
    net = sumolib.net.readNet(net_xml)
    edges = [e for e in net.getEdges() if e.getFunction() != "internal"]
    lane_m = sum(e.getLaneNumber() * e.getLength() for e in edges if e.allows(vclass))
    xmin, ymin, xmax, ymax = net.getBoundary()
    return {"edges": len(edges), "edges_for_vclass": sum(1 for e in edges if e.allows(vclass)),
            "lane_km": round(lane_m / 1000.0, 3), "junctions": len(net.getNodes()),
            "traffic_lights": len(net.getTrafficLights()),
            "size_m": [round(xmax - xmin, 1), round(ymax - ymin, 1)]}


def build_net(extract, work, name, a):
    cmd = ["netconvert", "--osm-files", extract, "-o", name + ".net.xml", "--keep-edges.by-vclass", a.vclass]
    cmd += NETCONVERT_OPTIONS
    run(cmd, work, a.timeout, "netconvert", extract)
    net_xml = os.path.join(work, name + ".net.xml")
    if not os.path.exists(net_xml):
        raise ScenarioError("%s: netconvert wrote no net" % extract)
    data = clean_xml(net_xml)
    with open(net_xml, "wb") as f:  # randomTrips.py reads the cleaned plain net
        f.write(data)
    facts = net_facts(net_xml, a.vclass)
    if facts["edges_for_vclass"] == 0 or facts["lane_km"] <= 0:
        raise ScenarioError("%s: the net has no road for %s after netconvert (%d edges; it drops roads not "
                            "connected to others)" % (extract, a.vclass, facts["edges"]))
    write_gz(data, os.path.join(work, name + ".net.xml.gz"))
    return cmd, net_xml, facts


def fmt(x):
    return ("%.3f" % x).rstrip("0").rstrip(".")


def make_demand(extract, work, name, net_xml, facts, a):
    end = a.hours * 3600.0
    period = a.period if a.period is not None else 3600.0 / (a.density * facts["lane_km"])
    period = float(fmt(period))
    if period <= 0:
        raise ScenarioError("%s: the period %g s rounds to 0 (lower --density)" % (extract, period))
    cmd = [sys.executable, RANDOM_TRIPS, "-n", os.path.basename(net_xml), "--seed", str(a.seed),
           "-b", "0", "-e", fmt(end), "-p", fmt(period), "--fringe-factor", fmt(a.fringe_factor),
           "--min-distance", fmt(a.min_distance), "--min-distance.fringe", "10", "--allow-fringe.min-length", "1000",
           "--lanes", "--remove-loops", "--vclass", a.vclass, "--vehicle-class", a.vclass, "--prefix", a.prefix,
           "--trip-attributes", 'departLane="best"', "--fringe-start-attributes", 'departSpeed="max"',
           "--validate", "-o", name + ".trips.xml", "-r", name + ".rou.xml"]
    if not os.path.exists(RANDOM_TRIPS):
        raise ScenarioError("%s: %s missing (install the Debian package sumo-tools)" % (extract, RANDOM_TRIPS))
    run(cmd, work, a.timeout, "randomTrips.py", extract)
    rou = os.path.join(work, name + ".rou.xml")
    if not os.path.exists(rou):
        raise ScenarioError("%s: randomTrips.py wrote no routes" % extract)
    data = clean_xml(rou)
    vehicles = len(re.findall(rb"<vehicle ", data))
    if vehicles == 0:
        raise ScenarioError("%s: no trip could be routed on the net (%d edges for %s)"
                            % (extract, facts["edges_for_vclass"], a.vclass))
    write_gz(data, os.path.join(work, name + ".rou.xml.gz"))
    return cmd, period, vehicles


SUMOCFG = """<?xml version="1.0" encoding="UTF-8"?>
<!-- made by tools/osm_scenario.py from {extract} (seed {seed}); see scenario.json -->
<sumoConfiguration>
    <input>
        <net-file value="{name}.net.xml.gz"/>
        <route-files value="{name}.rou.xml.gz"/>
    </input>
    <time>
        <begin value="0"/>
        <end value="{end}"/>
        <step-length value="1"/>
    </time>
    <processing>
        <time-to-teleport value="300"/>
    </processing>
    <report>
        <no-step-log value="true"/>
    </report>
    <random_number>
        <seed value="{seed}"/>
    </random_number>
</sumoConfiguration>
"""


def relative_cmd(cmd, extract):
    """A command as recorded: SUMO's paths and the extract named, no temporary folder."""
    out = []
    for c in cmd:
        if c == sys.executable:
            c = "python3"
        elif c == extract:
            c = "EXTRACT"
        elif c == RANDOM_TRIPS:
            c = "$SUMO_HOME/tools/randomTrips.py"
        out.append(c)
    return out


def build(extract, work, name, a):
    counts = check_extract(extract, a.vclass)
    net_cmd, net_xml, facts = build_net(extract, work, name, a)
    trip_cmd, period, vehicles = make_demand(extract, work, name, net_xml, facts, a)
    end = fmt(a.hours * 3600.0)
    with open(os.path.join(work, name + ".sumocfg"), "w") as f:
        f.write(SUMOCFG.format(extract=os.path.basename(extract).replace("--", "-"), seed=a.seed, name=name, end=end))
    record = {
        "format": FORMAT, "tool": TOOL,
        "extract": {"path": extract, "sha256": sha256(extract), "bytes": os.path.getsize(extract), **counts},
        "options": {"name": name, "seed": a.seed, "hours": a.hours, "density_per_lane_km_h": a.density
                    if a.period is None else None, "period_s": period, "period_given": a.period is not None,
                    "fringe_factor": a.fringe_factor, "vclass": a.vclass, "min_distance_m": a.min_distance,
                    "prefix": a.prefix},
        "sumo_version": sumo_version(),
        "net": dict(facts, file=name + ".net.xml.gz"),
        "demand": {"file": name + ".rou.xml.gz", "departures_per_hour": round(3600.0 / period, 1),
                   "vehicles": vehicles, "begin_s": 0, "end_s": float(end)},
        "sumocfg": name + ".sumocfg",
        "commands": {"netconvert": relative_cmd(net_cmd, extract), "randomTrips": relative_cmd(trip_cmd, extract)},
    }
    with open(os.path.join(work, "scenario.json"), "w") as f:
        f.write(json.dumps(record, indent=2) + "\n")
    for tmp in (name + ".net.xml", name + ".rou.xml", name + ".trips.xml"):
        if os.path.exists(os.path.join(work, tmp)):
            os.remove(os.path.join(work, tmp))
    for f in os.listdir(work):  # what else the tools left (duarouter's alternatives, ...)
        if f not in (name + ".net.xml.gz", name + ".rou.xml.gz", name + ".sumocfg", "scenario.json"):
            os.remove(os.path.join(work, f))
    return record


def ours(folder):
    try:
        with open(os.path.join(folder, "scenario.json")) as f:
            return json.load(f).get("tool") == TOOL
    except (OSError, ValueError, AttributeError):
        return False


def check_out(out):
    if os.path.lexists(out) and (not os.path.isdir(out) or (os.listdir(out) and not ours(out))):
        raise ScenarioError("%s: exists and is not a scenario folder made by %s (remove it or choose another "
                            "--out)" % (out, TOOL))


def install(work, out):
    """Renames the finished folder into place; a previous folder of this tool is replaced."""
    if os.path.lexists(out):
        check_out(out)
        old = out + ".old-%d" % os.getpid()
        os.rename(out, old)
        os.rename(work, out)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.rename(work, out)


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    extract = os.path.abspath(a.extract)
    out = os.path.abspath(a.out)
    name = a.name or default_name(extract)
    if not re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_.-]*", name):
        print("osm_scenario: --name %r: letters, digits, _ . - only" % name, file=sys.stderr)
        return 2
    parent = os.path.dirname(out)
    work = None
    try:
        check_out(out)
        os.makedirs(parent, exist_ok=True)
        work = tempfile.mkdtemp(prefix="." + os.path.basename(out) + ".part-", dir=parent)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(work, 0o777 & ~umask)  # mkdtemp's 0700 would outlive the rename
        record = build(extract, work, name, a)
        install(work, out)
        work = None
    except ScenarioError as e:
        print("osm_scenario: %s" % e, file=sys.stderr)
        return 1
    except OSError as e:
        print("osm_scenario: %s: %s" % (e.filename or out, e.strerror or e), file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("osm_scenario: interrupted; %s not written" % out, file=sys.stderr)
        return 130
    finally:
        if work:
            shutil.rmtree(work, ignore_errors=True)
    n, d = record["net"], record["demand"]
    print("osm_scenario: wrote %s: %d edges, %.1f lane km, %d traffic lights, %.0f m x %.0f m; %d vehicles over "
          "%g h (one departure every %g s, seed %d)" % (out, n["edges"], n["lane_km"], n["traffic_lights"],
                                                        n["size_m"][0], n["size_m"][1], d["vehicles"], a.hours,
                                                        record["options"]["period_s"], a.seed))
    return 0


if __name__ == "__main__":
    sys.exit(main())
