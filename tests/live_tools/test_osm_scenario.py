#!/usr/bin/env python3
"""ctest LiveTools.OsmScenario: tools/osm_scenario.py on the shared OpenStreetMap extract.

    python3 tests/live_tools/test_osm_scenario.py [UABS]

- the scenario of 30 min of demand (seed 1): `sumo -c x.sumocfg --end 300` (from another
  folder, without SUMO_HOME) exits 0 without errors, vehicles depart and arrive (its
  --duration-log.statistics and a tripinfo output in a temporary folder), the .sumocfg
  names its files by relative path and no output; scenario.json has the seed, the SUMO
  version `sumo --version` prints and the extract's sha256 (computed here);
- the same seed gives byte-identical files (another output folder, and the same one
  again), another seed the same net and other routes;
- a missing file, a truncated gzip, a non-XML file, an XML file that is not OSM, an OSM
  file without highways: exit 1, a message naming the file, no traceback, no output
  folder and no temporary folder left; a folder that is not the tool's is not replaced;
- with UABS (ctest passes it): `uabs live urban --sumocfg x.sumocfg --set live.windows=2`
  (embedded libsumo) flies 2 windows with ground users on the OSM city.
Exit 77 (ctest: skipped) when the extract (../shared/scenarios/osm, or $UABS_OSM_EXTRACT)
or sumo is absent.
"""
import gzip
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "tools", "osm_scenario.py")
SKIP = 77
EXTRACT = os.environ.get("UABS_OSM_EXTRACT") or os.path.abspath(
    os.path.join(ROOT, "..", "shared", "scenarios", "osm", "badhersfeld_bbox.osm.xml.gz"))
NAME = "badhersfeld_bbox"


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def tool(*args):
    return subprocess.run([sys.executable, TOOL] + list(args), capture_output=True, text=True, timeout=900)


def make(out, *args):
    t = time.time()
    p = tool(EXTRACT, "--out", out, "--hours", "0.5", *args)
    if p.returncode != 0:
        fail("osm_scenario exited %d: %s%s" % (p.returncode, p.stdout, p.stderr))
    print("%s (%.1f s)" % (p.stdout.strip(), time.time() - t))
    return sorted(os.listdir(out))


def read(path):
    with open(path, "rb") as f:
        return f.read()


def sha256(path):
    return hashlib.sha256(read(path)).hexdigest()


def check_record(out):
    rec = json.load(open(os.path.join(out, "scenario.json")))
    if rec["extract"]["sha256"] != sha256(EXTRACT):
        fail("scenario.json extract sha256 %s is not the extract's" % rec["extract"]["sha256"])
    version = re.search(r"Version (\S+)", subprocess.run(["sumo", "--version"], capture_output=True,
                                                         text=True).stdout).group(1)
    if rec["sumo_version"] != version:
        fail("scenario.json sumo_version %s, sumo says %s" % (rec["sumo_version"], version))
    o = rec["options"]
    if o["seed"] != 1 or o["hours"] != 0.5 or o["vclass"] != "passenger" or not o["period_s"] > 0:
        fail("scenario.json options: %s" % o)
    if not (rec["demand"]["vehicles"] > 0 and rec["net"]["edges"] > 0 and rec["net"]["lane_km"] > 0):
        fail("scenario.json facts: %s %s" % (rec["net"], rec["demand"]))
    routes = ET.parse(gzip.open(os.path.join(out, NAME + ".rou.xml.gz"))).getroot()
    n = sum(1 for v in routes.iter("vehicle"))
    if n != rec["demand"]["vehicles"]:
        fail("scenario.json says %d vehicles, the route file has %d" % (rec["demand"]["vehicles"], n))
    departs = [float(v.get("depart")) for v in routes.iter("vehicle")]
    if departs != sorted(departs) or departs[-1] > 1800:
        fail("departures not sorted or after the 30 min of demand (last %g s)" % departs[-1])
    expected = 1800.0 / o["period_s"]
    if not 0.8 * expected <= n <= expected + 1:
        fail("%d vehicles for %.0f departures (period %g s): too many trips were dropped" % (n, expected, o["period_s"]))
    return rec


def check_cfg(out):
    cfg = ET.parse(os.path.join(out, NAME + ".sumocfg")).getroot()
    files = [el.get("value") for tag in ("net-file", "route-files") for el in cfg.iter(tag)]
    if files != [NAME + ".net.xml.gz", NAME + ".rou.xml.gz"]:
        fail("the .sumocfg names %s" % files)
    outputs = [el.tag for el in cfg.iter() if "output" in el.tag or el.tag in ("log", "error-log", "save-state.times")]
    if outputs:
        fail("the .sumocfg names outputs: %s" % outputs)
    if [el.get("value") for el in cfg.iter("step-length")] != ["1"]:
        fail("the .sumocfg's step length is not 1 s")


def run_sumo(out, tmp):
    trip = os.path.join(tmp, "tripinfo.xml")
    env = {k: v for k, v in os.environ.items() if k != "SUMO_HOME"}
    p = subprocess.run(["sumo", "-c", os.path.join(out, NAME + ".sumocfg"), "--end", "300", "--duration-log.statistics",
                        "--tripinfo-output", trip, "--no-warnings"], cwd=tmp, env=env, capture_output=True, text=True,
                       timeout=600)
    text = p.stdout + p.stderr
    if p.returncode != 0 or "Error" in text:
        fail("sumo exited %d:\n%s" % (p.returncode, text[-3000:]))
    inserted = int(re.search(r"Inserted: (\d+)", text).group(1))
    trips = list(ET.parse(trip).getroot().iter("tripinfo"))
    if inserted < 50 or len(trips) < 10:
        fail("in 300 s %d vehicles departed and %d arrived" % (inserted, len(trips)))
    mean = sum(float(t.get("duration")) for t in trips) / len(trips)
    length = sum(float(t.get("routeLength")) for t in trips) / len(trips)
    print("sumo --end 300: %d vehicles departed, %d arrived, mean trip %.0f s, %.0f m" % (inserted, len(trips), mean,
                                                                                     length))


def check_same(a, b, what):
    if sorted(os.listdir(a)) != sorted(os.listdir(b)):
        fail("%s: other files: %s vs %s" % (what, sorted(os.listdir(a)), sorted(os.listdir(b))))
    for f in os.listdir(a):
        if read(os.path.join(a, f)) != read(os.path.join(b, f)):
            fail("%s: %s differs" % (what, f))


def check_seeds(tmp, a):
    b = os.path.join(tmp, "again")
    make(b, "--seed", "1")
    check_same(a, b, "the same seed in another folder")
    make(b, "--seed", "1")  # replaces the tool's own folder
    check_same(a, b, "the same seed into the same folder again")
    c = os.path.join(tmp, "other")
    make(c, "--seed", "2")
    if read(os.path.join(a, NAME + ".net.xml.gz")) != read(os.path.join(c, NAME + ".net.xml.gz")):
        fail("another seed changed the net")
    if read(os.path.join(a, NAME + ".rou.xml.gz")) == read(os.path.join(c, NAME + ".rou.xml.gz")):
        fail("another seed gave the same routes")
    print("same seed: byte-identical files; seed 2: the same net, other routes")


HOSTILE = {
    "not_osm.osm.xml": b'<?xml version="1.0"?>\n<routes><vehicle id="a" depart="0"/></routes>\n',
    "not_xml.osm": b"this is no XML at all\n",
    "no_roads.osm": b'<?xml version="1.0"?>\n<osm version="0.6"><node id="1" lat="50.0" lon="9.0"/>'
                    b'<node id="2" lat="50.001" lon="9.0"/><way id="3"><nd ref="1"/><nd ref="2"/>'
                    b'<tag k="highway" v="footway"/></way><way id="4"><nd ref="1"/><nd ref="2"/>'
                    b'<tag k="building" v="yes"/></way></osm>\n',
}


def check_hostile(tmp):
    bad = os.path.join(tmp, "bad")
    os.makedirs(bad)
    paths = [os.path.join(bad, "missing.osm.gz")]
    with open(EXTRACT, "rb") as f:
        head = f.read(200000)
    paths.append(os.path.join(bad, "truncated.osm.xml.gz"))
    open(paths[-1], "wb").write(head)
    for name, data in HOSTILE.items():
        paths.append(os.path.join(bad, name))
        open(paths[-1], "wb").write(data)
    out = os.path.join(tmp, "bad_out")
    for path in paths:
        p = tool(path, "--out", out)
        if p.returncode != 1 or path not in p.stderr or "Traceback" in p.stderr + p.stdout:
            fail("%s: exit %d, stderr %r" % (os.path.basename(path), p.returncode, p.stderr))
        print("%s: %s" % (os.path.basename(path), p.stderr.strip().split(": ", 2)[-1]))
        left = [f for f in os.listdir(tmp) if f.startswith(".bad_out") or f == "bad_out"]
        if left:
            fail("%s: left %s behind" % (os.path.basename(path), left))
    mine = os.path.join(tmp, "mine")
    os.makedirs(mine)
    open(os.path.join(mine, "notes.txt"), "w").write("keep")
    p = tool(EXTRACT, "--out", mine)
    if p.returncode != 1 or mine not in p.stderr or os.listdir(mine) != ["notes.txt"]:
        fail("a folder not made by the tool: exit %d, %r, now %s" % (p.returncode, p.stderr, os.listdir(mine)))


def check_live(uabs, out, tmp):
    state = os.path.join(tmp, "state")
    t = time.time()
    p = subprocess.run([uabs, "live", "urban", "--state", state, "--sumocfg", os.path.join(out, NAME + ".sumocfg"),
                        "--backend", "embedded", "--set", "live.windows=2", "--set", "live.synchronous=true"],
                       capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        fail("uabs live exited %d:\n%s\n%s" % (p.returncode, p.stdout, p.stderr[-3000:]))
    windows = [json.loads(l) for l in open(os.path.join(state, "live", "windows.jsonl")) if l.strip()]
    if len(windows) != 2 or any(w["steps"] < 60 for w in windows) or not any(
            w["ground_users"]["max"] > 0 for w in windows):
        fail("uabs live flew %s" % [(w["window"], w["steps"], w["ground_users"]) for w in windows])
    print("uabs live: 2 windows on the OSM city (%.0f s): steps %s, ground users %s" % (
        time.time() - t, [w["steps"] for w in windows], [w["ground_users"]["mean"] for w in windows]))


def main():
    if not os.path.exists(EXTRACT):
        print("SKIP: OpenStreetMap extract not found at %s (it lives in ../shared/scenarios/osm; or set "
              "UABS_OSM_EXTRACT)" % EXTRACT)
        return SKIP
    if shutil.which("sumo") is None or shutil.which("netconvert") is None:
        print("SKIP: sumo / netconvert not installed")
        return SKIP
    uabs = sys.argv[1] if len(sys.argv) > 1 else None
    tmp = tempfile.mkdtemp(prefix="uabs-osm-")
    try:
        a = os.path.join(tmp, "city")
        files = make(a, "--seed", "1")
        if files != sorted([NAME + ".net.xml.gz", NAME + ".rou.xml.gz", NAME + ".sumocfg", "scenario.json"]):
            fail("the folder has %s" % files)
        check_record(a)
        check_cfg(a)
        run_sumo(a, tmp)
        check_seeds(tmp, a)
        check_hostile(tmp)
        if uabs:
            check_live(uabs, a, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
