#!/usr/bin/env python3
"""ctest LiveTools.DayScenario.<name>: tools/make_day_scenario.py on a real scenario.

    python3 tests/live_tools/test_day_scenario.py default|bologna

- hours=2 (default profile): `sumo -c day.sumocfg --end 4000` exits 0 without errors, the
  vehicles of hour 1 ("#h1") depart at or after 3600 s, those of hour 0 from before (tripinfo
  into a temporary folder); departures in day.rou.xml are sorted, ids unique; the written
  configuration names no output and nothing of the scenario is copied;
- profile "flat" gives exactly the scenario's vehicles every hour, --scale 2 twice as many;
- a profile file "1 0" over 3 hours gives no vehicle in hour 1 and all of them in hours 0, 2;
- the same --seed gives byte-identical files, another seed a different route file;
- (default only) a demand of every kind on the default net: a named route, a route
  distribution, an inline route with a timed stop, a trip, a flow, a vType: ids and
  references suffixed consistently, times shifted, and sumo runs both hours of it.
Exit 77 (ctest: skipped) when the scenario is absent (Bologna lives in ../shared/scenarios,
or $UABS_BOLOGNA_DIR).
"""
import gzip
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "tools", "make_day_scenario.py")


def scenario(name):
    if name == "default":
        return os.path.join(ROOT, "sumo_scenarios", "default", "default.sumocfg")
    d = os.environ.get("UABS_BOLOGNA_DIR") or os.path.join(ROOT, "..", "shared", "scenarios", "bologna")
    return os.path.abspath(os.path.join(d, "joined", "run.sumocfg"))


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def make(cfg, out, *args):
    p = subprocess.run([sys.executable, TOOL, cfg, "--out", out] + list(args), capture_output=True, text=True)
    print(p.stdout, end="")
    if p.returncode != 0:
        fail("make_day_scenario exited %d: %s" % (p.returncode, p.stderr))
    return p.stdout


def demand_count(cfg):
    """Number of vehicles in the scenario's route files (read independently of the tool)."""
    base = os.path.dirname(cfg)
    value = [o.get("value") for o in ET.parse(cfg).iter("route-files")][0]
    n = 0
    for f in value.split(","):
        path = os.path.join(base, f.strip())
        with open(path, "rb") as fh:
            gz = fh.read(2) == b"\x1f\x8b"
        root = ET.parse(gzip.open(path) if gz else path).getroot()
        n += sum(1 for el in root if el.tag in ("vehicle", "trip"))
    return n


def per_hour(rou):
    counts = {}
    for el in ET.parse(rou).getroot():
        if el.tag in ("vehicle", "trip"):
            h = int(re.search(r"#h(\d+)", el.get("id")).group(1))
            counts[h] = counts.get(h, 0) + 1
    return counts


SYNTHETIC = """<routes>
    <vType id="slow" maxSpeed="5"/>
    <route id="r0" edges="A0A1 A1A2"/>
    <routeDistribution id="rd"><route refId="r0" probability="1"/></routeDistribution>
    <flow id="f0" begin="0" end="3000" vehsPerHour="60" route="r0"/>
    <vehicle id="v0" depart="10" route="r0" type="slow"/>
    <vehicle id="v1" depart="20" route="rd"/>
    <vehicle id="v2" depart="30"><route id="inl" edges="A0A1 A1A2"/><stop lane="A1A2_0" endPos="60" until="100"/></vehicle>
    <trip id="t0" depart="40" from="A0A1" to="A1A2"/>
    <vehicle id="v3" depart="3590" route="r0"/>
</routes>
"""


def demand_kinds(default_cfg, tmp):
    src = os.path.join(tmp, "kinds")
    os.makedirs(src)
    with open(os.path.join(src, "kinds.rou.xml"), "w") as f:
        f.write(SYNTHETIC)
    net = os.path.join(os.path.dirname(default_cfg), "default.net.xml.gz")
    with open(os.path.join(src, "kinds.sumocfg"), "w") as f:
        f.write('<configuration><input><net-file value="%s"/><route-files value="kinds.rou.xml"/></input>'
                '<output><tripinfo-output value="never.xml"/></output></configuration>\n' % net)
    out = os.path.join(tmp, "kinds_day")
    make(os.path.join(src, "kinds.sumocfg"), out, "--hours", "2", "--profile", "flat")
    root = ET.parse(os.path.join(out, "day.rou.xml")).getroot()
    els = {el.get("id"): el for el in root}
    want = {"slow", "r0#h0", "r0#h1", "rd#h0", "rd#h1", "f0#h0", "f0#h1", "t0#h1", "v0#h1", "v1#h1", "v2#h1", "v3#h1"}
    if not want <= set(els) or sum(1 for el in root if el.tag == "vType") != 1:
        fail("synthetic demand: ids %s, want %s and one vType" % (sorted(els), sorted(want)))
    checks = [(els["v0#h1"].get("route"), "r0#h1"), (els["v1#h1"].get("route"), "rd#h1"),
              (els["rd#h1"][0].get("refId"), "r0#h1"), (els["f0#h1"].get("route"), "r0#h1"),
              (els["f0#h1"].get("begin"), "3600"), (els["f0#h1"].get("end"), "6600"),
              (els["v2#h1"].find("route").get("id"), "inl#h1"), (els["v2#h1"].find("stop").get("until"), "3700"),
              (els["v3#h0"].get("depart"), "3590"), (els["v0#h1"].get("depart"), "3610")]
    for got, expected in checks:
        if got != expected:
            fail("synthetic demand: %r where %r was expected" % (got, expected))
    trip = os.path.join(tmp, "kinds_tripinfo.xml")
    p = subprocess.run(["sumo", "-c", os.path.join(out, "day.sumocfg"), "--no-step-log", "--tripinfo-output", trip,
                        "--tripinfo-output.write-unfinished"],
                       capture_output=True, text=True)
    if p.returncode != 0 or "Error" in p.stderr:
        fail("sumo on the synthetic day exited %d: %s" % (p.returncode, p.stderr))
    if os.path.exists(os.path.join(src, "never.xml")):
        fail("the original tripinfo-output was kept")
    ids = {t.get("id"): float(t.get("depart")) for t in ET.parse(trip).getroot().iter("tripinfo")}
    h1 = [d for i, d in ids.items() if "#h1" in i]
    if not {"v2#h1", "t0#h1", "v3#h1"} <= set(ids) or not any(i.startswith("f0#h1.") for i in ids) or min(h1) < 3600:
        fail("synthetic day: vehicles run %s" % sorted(ids))
    print("synthetic demand of every kind: %d trips over two hours, references consistent" % len(ids))


def main():
    name = sys.argv[1] if len(sys.argv) > 1 else "default"
    cfg = scenario(name)
    if not os.path.exists(cfg):
        print("SKIP: scenario %s not found at %s (Bologna lives in ../shared/scenarios; "
              "or run tools/fetch_bologna.sh and set UABS_BOLOGNA_DIR)" % (name, cfg))
        return 77
    scen_before = sorted(os.listdir(os.path.dirname(cfg)))
    n = demand_count(cfg)
    with tempfile.TemporaryDirectory(prefix="uabs-day-") as tmp:
        # 1. two hours, run in sumo
        out = os.path.join(tmp, "two")
        make(cfg, out, "--hours", "2", "--seed", "1")
        if sorted(os.listdir(out)) != ["day.rou.xml", "day.sumocfg"]:
            fail("unexpected files written: %s" % os.listdir(out))
        day_cfg = ET.parse(os.path.join(out, "day.sumocfg")).getroot()
        opts = {o.tag: o.get("value") for sec in day_cfg for o in sec}
        bad = [k for k in opts if "output" in k or k in ("log", "save-state.prefix")]
        if bad:
            fail("the day configuration keeps output options %s" % bad)
        if not os.path.isabs(opts["net-file"]) or not os.path.exists(opts["net-file"]):
            fail("net-file is not an existing absolute path: %s" % opts["net-file"])
        ids, departs = set(), []
        for el in ET.parse(os.path.join(out, "day.rou.xml")).getroot():
            if el.tag in ("vehicle", "trip"):
                if el.get("id") in ids:
                    fail("duplicate id %s" % el.get("id"))
                ids.add(el.get("id"))
                departs.append(float(el.get("depart")))
        if departs != sorted(departs):
            fail("departures in day.rou.xml are not sorted")
        trip = os.path.join(tmp, "tripinfo.xml")
        log = os.path.join(tmp, "sumo.log")
        p = subprocess.run(["sumo", "-c", os.path.join(out, "day.sumocfg"), "--end", "4000", "--no-step-log",
                            "--tripinfo-output", trip, "--tripinfo-output.write-unfinished", "--log", log],
                           capture_output=True, text=True)
        logtext = open(log).read() if os.path.exists(log) else ""
        if p.returncode != 0 or "Error" in logtext:
            fail("sumo exited %d:\n%s\n%s" % (p.returncode, p.stderr, logtext))
        h0, h1 = [], []
        for t in ET.parse(trip).getroot().iter("tripinfo"):
            (h1 if t.get("id").split("#h")[1].split(".")[0] == "1" else h0).append(float(t.get("depart")))
        if not h1 or min(h1) < 3600:
            fail("hour-1 vehicles must depart at or after 3600 s: %d of them, first at %s"
                 % (len(h1), min(h1) if h1 else None))
        if not h0 or min(h0) >= 3600:
            fail("hour-0 vehicles must start departing before 3600 s: %d of them" % len(h0))
        print("sumo ran the two-hour day: %d hour-0 and %d hour-1 vehicles departed by 4000 s "
              "(hour 1 from %.0f s)" % (len(h0), len(h1), min(h1)))

        # 2. flat profile and scale: exact counts
        make(cfg, os.path.join(tmp, "flat"), "--hours", "2", "--profile", "flat")
        c = per_hour(os.path.join(tmp, "flat", "day.rou.xml"))
        if c != {0: n, 1: n}:
            fail("flat profile: expected %d vehicles per hour, got %s" % (n, c))
        make(cfg, os.path.join(tmp, "x2"), "--hours", "1", "--profile", "flat", "--scale", "2")
        c = per_hour(os.path.join(tmp, "x2", "day.rou.xml"))
        if c != {0: 2 * n}:
            fail("--scale 2: expected %d vehicles, got %s" % (2 * n, c))

        # 3. a zero hour
        prof = os.path.join(tmp, "profile.txt")
        with open(prof, "w") as f:
            f.write("# hour factors, cyclic\n1\n0\n")
        make(cfg, os.path.join(tmp, "zero"), "--hours", "3", "--profile", prof)
        c = per_hour(os.path.join(tmp, "zero", "day.rou.xml"))
        if c.get(1, 0) != 0 or c.get(0) != n or c.get(2) != n:
            fail("profile 1,0: expected {0: %d, 2: %d} and no hour 1, got %s" % (n, n, c))

        # 4. seeds
        files = {}
        for tag, seed in (("a", "7"), ("b", "7"), ("c", "8")):
            make(cfg, os.path.join(tmp, tag), "--hours", "3", "--seed", seed)
            files[tag] = [open(os.path.join(tmp, tag, f), "rb").read() for f in ("day.rou.xml", "day.sumocfg")]
        if files["a"] != files["b"]:
            fail("the same --seed gave different files")
        if files["a"][0] == files["c"][0]:
            fail("another --seed gave the same route file")
        if name == "default":
            demand_kinds(cfg, tmp)
    if sorted(os.listdir(os.path.dirname(cfg))) != scen_before:
        fail("the scenario folder changed")
    print("PASS: make_day_scenario on %s (%d vehicles per hour of demand)" % (name, n))
    return 0


if __name__ == "__main__":
    sys.exit(main())
