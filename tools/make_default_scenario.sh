#!/usr/bin/env bash
# Regenerates sumo_scenarios/default/: the urban-like scenario that ships with uabs, so a
# fresh clone runs the urban experiment without downloading anything.
#
#   bash tools/make_default_scenario.sh [OUT_DIR]     (default: sumo_scenarios/default)
#
# What it makes (all deterministic: fixed seeds; SUMO 1.15 from Debian):
#   default.net.xml.gz   an 11 x 7 junction grid, 150 m blocks (about 1500 m x 900 m),
#                        junctions perturbed by up to 20 m, two-lane arterials (row 3,
#                        columns D and H) with traffic lights where they meet other roads,
#                        a few local streets removed (the net stays strongly connected)
#   background.rou.xml.gz  one hour of random background trips (randomTrips.py, seed 42,
#                        one departure every 2.5 s, routed by duarouter)
#   default.sumocfg      net + background routes, 1 s steps, no outputs
#   README.md            what is here and how it was made
# Needs: netgenerate, netconvert, duarouter and python3 with SUMO's tools (sumo-tools).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="${1:-$ROOT/sumo_scenarios/default}"
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
for tool in netgenerate netconvert duarouter python3; do
  command -v "$tool" >/dev/null 2>&1 || { echo "make_default_scenario: '$tool' not found (install sumo and sumo-tools)" >&2; exit 1; }
done
[ -f "$SUMO_HOME/tools/randomTrips.py" ] || { echo "make_default_scenario: $SUMO_HOME/tools/randomTrips.py missing (install sumo-tools)" >&2; exit 1; }

# Drops the tools' comment headers (they name temporary paths and the date), so that a
# rerun gives byte-identical files.
strip_header() {
  python3 -c 'import re, sys; p = sys.argv[1]; s = open(p).read(); open(p, "w").write(re.sub(r"<!--.*?-->\s*", "", s, flags=re.S))' "$1"
}

# Drops the XML schema reference (xsi:noNamespaceSchemaLocation) of the root element:
# SUMO looks a referenced schema up under $SUMO_HOME/data/xsd and, without SUMO_HOME (as
# Debian's sumo package leaves it), fails with "invalid document structure". Without the
# reference the files load in plain `sumo` / `sumo-gui`; the content is unchanged.
strip_schema() {
  python3 -c 'import re, sys; p = sys.argv[1]; s = open(p).read(); open(p, "w").write(re.sub(r"\s+xmlns:xsi=\"[^\"]*\"\s+xsi:noNamespaceSchemaLocation=\"[^\"]*\"", "", s, count=1))' "$1"
}

mkdir -p "$OUT"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

# 1. A perturbed grid as plain XML (nodes, edges).
netgenerate --grid --grid.x-number 11 --grid.y-number 7 --grid.x-length 150 --grid.y-length 150 \
  --perturb-x "normc(0,8,-20,20)" --perturb-y "normc(0,8,-20,20)" --seed 7 \
  --default.speed 13.89 --no-turnarounds false \
  --plain-output-prefix "$WORK/plain" -o /dev/null --no-warnings >/dev/null

# 2. Urban structure: arterials, traffic lights, a few missing local streets.
python3 - "$WORK" <<'PY'
import random, sys, xml.etree.ElementTree as ET
work = sys.argv[1]
nodes_tree = ET.parse(f"{work}/plain.nod.xml"); nodes = nodes_tree.getroot()
edges_tree = ET.parse(f"{work}/plain.edg.xml"); edges = edges_tree.getroot()
rng = random.Random(11)
cols = "ABCDEFGHIJK"
ART_ROW, ART_COLS = 3, {"D", "H"}
def is_arterial_node(n):  # node ids are <column letter><row digit>
    return n[1:] == str(ART_ROW) or n[0] in ART_COLS
def is_arterial_edge(e):
    a, b = e.get("from"), e.get("to")
    return (a[1:] == b[1:] == str(ART_ROW)) or (a[0] == b[0] and a[0] in ART_COLS)
for e in edges.findall("edge"):
    if is_arterial_edge(e):
        e.set("numLanes", "2"); e.set("speed", "16.67"); e.set("priority", "3")
    else:
        e.set("numLanes", "1"); e.set("speed", "13.89"); e.set("priority", "1")
# Remove some local streets (both directions) while the net stays strongly connected.
def connected(edge_list):
    adj, radj, names = {}, {}, set()
    for e in edge_list:
        a, b = e.get("from"), e.get("to"); names |= {a, b}
        adj.setdefault(a, []).append(b); radj.setdefault(b, []).append(a)
    start = next(iter(names))
    for g in (adj, radj):
        seen, todo = {start}, [start]
        while todo:
            for m in g.get(todo.pop(), []):
                if m not in seen: seen.add(m); todo.append(m)
        if seen != names: return False
    return True
pairs = {}
for e in edges.findall("edge"):
    if is_arterial_edge(e): continue
    key = tuple(sorted((e.get("from"), e.get("to"))))
    # only inner streets: keep the boundary ring intact
    if any(n[0] in "AK" or n[1:] in ("0", "6") for n in key) : continue
    pairs.setdefault(key, []).append(e)
removed = 0
for key in rng.sample(sorted(pairs), len(pairs)):
    if removed >= 9: break
    rest = [e for e in edges.findall("edge") if e not in pairs[key]]
    if connected(rest):
        for e in pairs[key]: edges.remove(e)
        removed += 1
# Junction control: traffic lights on the arterials, right-before-left elsewhere inside,
# priority on the boundary ring.
for n in nodes.findall("node"):
    nid = n.get("id")
    inner = nid[0] not in "AK" and nid[1:] not in ("0", "6")
    if is_arterial_node(nid) and inner:
        n.set("type", "traffic_light")
    elif inner:
        n.set("type", "right_before_left")
    else:
        n.set("type", "priority")
nodes_tree.write(f"{work}/urban.nod.xml"); edges_tree.write(f"{work}/urban.edg.xml")
print(f"make_default_scenario: removed {removed} local street pairs", file=sys.stderr)
PY

# 3. The network.
netconvert --node-files "$WORK/urban.nod.xml" --edge-files "$WORK/urban.edg.xml" \
  --tls.default-type static --tls.cycle.time 60 --junctions.corner-detail 5 \
  --output.street-names false --no-warnings -o "$WORK/default.net.xml" >/dev/null
strip_header "$WORK/default.net.xml"
strip_schema "$WORK/default.net.xml"
gzip -n -9 -c "$WORK/default.net.xml" >"$OUT/default.net.xml.gz"

# 4. Background traffic: one hour of random trips, routed.
python3 "$SUMO_HOME/tools/randomTrips.py" -n "$WORK/default.net.xml" --seed 42 -b 0 -e 3600 -p 2.5 \
  --fringe-factor 3 --min-distance 300 --prefix bg --validate \
  --trip-attributes 'departLane="best" departSpeed="max"' \
  -o "$WORK/background.trips.xml" -r "$WORK/background.rou.xml" >/dev/null
strip_header "$WORK/background.rou.xml"
strip_schema "$WORK/background.rou.xml"
gzip -n -9 -c "$WORK/background.rou.xml" >"$OUT/background.rou.xml.gz"

# 5. The SUMO configuration.
cat >"$OUT/default.sumocfg" <<'CFG'
<?xml version="1.0" encoding="UTF-8"?>
<!-- uabs default scenario; made by tools/make_default_scenario.sh (do not edit by hand) -->
<sumoConfiguration>
    <input>
        <net-file value="default.net.xml.gz"/>
        <route-files value="background.rou.xml.gz"/>
    </input>
    <time>
        <begin value="0"/>
        <end value="3600"/>
        <step-length value="1"/>
    </time>
    <processing>
        <time-to-teleport value="300"/>
    </processing>
    <report>
        <no-step-log value="true"/>
    </report>
    <random_number>
        <seed value="42"/>
    </random_number>
</sumoConfiguration>
CFG

nveh=$(gzip -dc "$OUT/background.rou.xml.gz" | grep -c "<vehicle ")
boundary=$(gzip -dc "$OUT/default.net.xml.gz" | grep -o 'convBoundary="[^"]*"' | head -1)
ntls=$(gzip -dc "$OUT/default.net.xml.gz" | grep -c "<tlLogic ")
cat >"$OUT/README.md" <<MD
# uabs default scenario

Made by \`tools/make_default_scenario.sh\` (deterministic; rerun it to regenerate). Do not edit by hand.

- \`default.net.xml.gz\`: netgenerate grid of 11 x 7 junctions, 150 m blocks, junctions perturbed
  (normc(0, 8, -20, 20) m), two-lane 60 km/h arterials on row 3 and columns D and H with
  $ntls traffic lights, one-lane 50 km/h local streets (right-before-left), a few inner local
  streets removed; $boundary.
- \`background.rou.xml.gz\`: $nveh background vehicles over one hour (randomTrips.py --seed 42 -p 2.5,
  fringe factor 3, trips of at least 300 m), routed by duarouter.
- \`default.sumocfg\`: the two above, 1 s steps, 0 to 3600 s, no output files.

The files name no XML schema (the tools' \`xsi:noNamespaceSchemaLocation\` attribute is
removed; nothing else changes), so \`sumo -c default.sumocfg\` and \`sumo-gui -c
default.sumocfg\` run as shipped, without \`SUMO_HOME\` (which Debian's sumo package does
not set; with a schema reference SUMO then fails with "invalid document structure").

Use it as \`sumo.sumocfg = "sumo_scenarios/default/default.sumocfg"\` (see docs/sumo.md).
MD
echo "make_default_scenario: wrote $OUT ($nveh background vehicles, $ntls traffic lights, $boundary)"
ls -l "$OUT"
