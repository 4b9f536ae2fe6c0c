#!/usr/bin/env bash
# Issue 22's multi-city study: three cities (Bologna joined, the bundled default scenario and
# an OSM-derived city) as K = 3 ranks of one `uabs live` with a shared initialisation, against
# each city flown alone, per seed. docs/cluster.md, "Three cities, one initialisation".
#
#   bash tools/multi_city_study.sh OUT [--seeds N] [--windows W]      (N = 10, W = 30)
#   python3 tools/multi_city_table.py OUT                              (the paired table)
#
# For every seed s = 0..N-1:
#   OUT/shared/seed_<s>/rank_<r>/  uabs live PRESET --ranks 3 --sumocfg bologna,default,osm
#                                  --seed s --windows W --set live.synchronous=true
#   OUT/alone/seed_<s>/<city>/     uabs live PRESET --sumocfg <city r> --seed s+r --windows W
#                                  --backend traci --set live.synchronous=true
# Rank r of a shared run flies with run seed s + r (src/live/live_ranks.cpp, rankOptions:
# o.seed = base.seed + rank); its SUMO seed, ground-user selection, learners and packets all
# derive from that run seed (src/live/live_settings.cpp, liveTraffic), so the alone run of
# city r with --seed s + r sees the same traffic and draws the same seeds: the pair differs
# only by the theta^0 exchange. The alone runs use --backend traci as the ranks do
# (--ranks implies it). Windows 0 and 1 fly before any exchanged theta^0 takes effect and
# come out equal in both (multi_city_table.py reports it).
#
# The scenarios are made once into OUT/scenarios/ for W windows of 300 s after the 300 s
# warm-up (H hours of demand): Bologna joined and the default scenario repeated hourly with a
# flat profile (tools/make_day_scenario.py, seed 1), the OSM city by tools/osm_scenario.py
# (seed 1). Resumable: finished state folders (W windows, or their simulation's end) are
# skipped, unfinished ones resume (uabs live's own restart: the window cut by the stop stays
# in the stream, so an interrupted run's windows are no longer aligned with its partner's;
# multi_city_table.py counts such seeds, rerun them from scratch for exact pairs). Progress
# and an ETA on stderr.
# Environment: UABS_BIN (build/uabs), PRESET (urban), SET (more "--set key=value" for every
# run), UABS_BOLOGNA_DIR (../shared/scenarios/bologna), UABS_OSM_EXTRACT
# (../shared/scenarios/osm/badhersfeld_bbox.osm.xml.gz), NICE (15), ARCHIVE (none): a folder
# that keeps every finished run's small logs (live.json, live/windows|tasks|run.jsonl,
# live/methods.json) in OUT's layout, with study.json; a run kept there counts as finished,
# so the study resumes on another machine from the archive, and multi_city_table.py reads
# the archive as it reads OUT.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() { echo "usage: multi_city_study.sh OUT [--seeds N] [--windows W]" >&2; exit 2; }
[ $# -ge 1 ] || usage
OUT="$1"; shift
SEEDS=10 WINDOWS=30
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) [ $# -ge 2 ] || usage; SEEDS="$2"; shift 2 ;;
    --windows) [ $# -ge 2 ] || usage; WINDOWS="$2"; shift 2 ;;
    *) usage ;;
  esac
done
[[ "$SEEDS" =~ ^[1-9][0-9]*$ && "$WINDOWS" =~ ^[1-9][0-9]*$ ]] || { echo "multi_city_study: --seeds and --windows take positive integers" >&2; exit 2; }
UABS="${UABS_BIN:-$ROOT/build/uabs}"
PRESET="${PRESET:-urban}"
NICE="${NICE:-15}"
BOLOGNA="${UABS_BOLOGNA_DIR:-$ROOT/../shared/scenarios/bologna}/joined/run.sumocfg"
EXTRACT="${UABS_OSM_EXTRACT:-$ROOT/../shared/scenarios/osm/badhersfeld_bbox.osm.xml.gz}"
DEFAULT="$ROOT/sumo_scenarios/default/default.sumocfg"
for f in "$UABS" "$BOLOGNA" "$EXTRACT" "$DEFAULT"; do
  [ -e "$f" ] || { echo "multi_city_study: $f not found" >&2; exit 1; }
done
read -r -a EXTRA <<< "${SET:-}"
CITIES=(bologna default osm)
# Demand for the warm-up, W windows and one window of margin, in whole hours.
HOURS=$(( (300 + (WINDOWS + 1) * 300 + 3599) / 3600 ))
mkdir -p "$OUT/scenarios" "$OUT/logs"
OUT="$(cd "$OUT" && pwd)"
SC="$OUT/scenarios"

# The study's record: a rerun must ask for the same windows and preset (more seeds are fine).
python3 - "$OUT/study.json" "$WINDOWS" "$HOURS" "$PRESET" "$UABS" "${SET:-}" "$SEEDS" <<'PY'
import json, os, sys
path, windows, hours, preset, uabs, extra, seeds = sys.argv[1:]
now = {"format": 1, "tool": "tools/multi_city_study.sh", "windows": int(windows), "hours_of_demand": int(hours),
       "preset": preset, "set": extra.split(), "cities": ["bologna", "default", "osm"],
       "seed_rule": "shared: --seed s, rank r flies seed s + r; alone: city r with --seed s + r",
       "alone_backend": "traci", "uabs": uabs}
if os.path.exists(path):
    old = json.load(open(path))
    diff = [k for k in now if k != "uabs" and old.get(k) != now[k]]
    if diff:
        sys.exit("multi_city_study: %s was made with other %s (%s): use another OUT"
                 % (path, ", ".join(diff), ", ".join("%s=%s" % (k, old.get(k)) for k in diff)))
    now["seeds"] = max(int(seeds), old.get("seeds", 0))
else:
    now["seeds"] = int(seeds)
open(path + ".tmp", "w").write(json.dumps(now, indent=2) + "\n")
os.replace(path + ".tmp", path)
PY

[ -f "$SC/bologna/day.sumocfg" ] || nice -n "$NICE" python3 "$ROOT/tools/make_day_scenario.py" "$BOLOGNA" \
  --out "$SC/bologna" --hours "$HOURS" --profile flat --seed 1 >"$OUT/logs/scenario_bologna.log"
[ -f "$SC/default/day.sumocfg" ] || nice -n "$NICE" python3 "$ROOT/tools/make_day_scenario.py" "$DEFAULT" \
  --out "$SC/default" --hours "$HOURS" --profile flat --seed 1 >"$OUT/logs/scenario_default.log"
[ -f "$SC/osm/osm.sumocfg" ] || nice -n "$NICE" python3 "$ROOT/tools/osm_scenario.py" "$EXTRACT" \
  --out "$SC/osm" --name osm --hours "$HOURS" --seed 1 >"$OUT/logs/scenario_osm.log"
CFGS=("$SC/bologna/day.sumocfg" "$SC/default/day.sumocfg" "$SC/osm/osm.sumocfg")

# Windows flown in a state folder (a window stopped at 0 steps by an interruption does not
# count), or W when its simulation ended.
ARCHIVE="${ARCHIVE:-}"
[ -z "$ARCHIVE" ] || { mkdir -p "$ARCHIVE"; ARCHIVE="$(cd "$ARCHIVE" && pwd)"; cp "$OUT/study.json" "$ARCHIVE/study.json"; }

# keep STATE: a finished run's small logs into the archive (same relative path; a run
# kept there already is left as it is).
# shellcheck source=live_runs.sh
source "$ROOT/tools/live_runs.sh"
keep() {
  [ -n "$ARCHIVE" ] || return 0
  [ -f "$ARCHIVE/${1#"$OUT"/}/live.json" ] || [ ! -f "$1/live.json" ] || live_keep "$1" "$ARCHIVE/${1#"$OUT"/}"
}

flown() {
  local state=$1
  if [ -n "$ARCHIVE" ] && [ ! -d "$state" ] && [ -f "$ARCHIVE/${state#"$OUT"/}/live.json" ]; then
    echo "$WINDOWS"; return  # kept finished in the archive
  fi
  [ -f "$state/live/run.jsonl" ] && tail -n 1 "$state/live/run.jsonl" | grep -q '"cause":"simulation_end"' && { echo "$WINDOWS"; return; }
  [ -f "$state/live/windows.jsonl" ] || { echo 0; return; }
  grep -vc '"steps":0,' "$state/live/windows.jsonl" || true
}

TOTAL=$(( SEEDS * 6 )) DONE_UNITS=0 RUN_UNITS=0 START=$(date +%s)
progress() {  # $1: label; units are city-runs (a shared run is 3)
  local now elapsed eta="?"
  now=$(date +%s); elapsed=$(( now - START ))
  [ "$DONE_UNITS" -ge "$TOTAL" ] && eta=0
  [ "$RUN_UNITS" -gt 0 ] && eta=$(( elapsed * (TOTAL - DONE_UNITS) / RUN_UNITS ))
  printf 'multi_city_study: %s; %d of %d city-runs done, %d s so far, ETA %s s\n' "$1" "$DONE_UNITS" "$TOTAL" "$elapsed" "$eta" >&2
}

run_shared() {
  local s=$1 state="$OUT/shared/seed_$1" left=0 r n
  for r in 0 1 2; do  # the rank with the fewest windows decides (a rank that ran ahead flies a few more)
    n=$(flown "$state/rank_$r"); [ $(( WINDOWS - n )) -le "$left" ] || left=$(( WINDOWS - n ))
  done
  if [ "$left" -le 0 ]; then
    for r in 0 1 2; do keep "$state/rank_$r"; done  # finished in OUT before the archive was asked for
    DONE_UNITS=$(( DONE_UNITS + 3 )); progress "seed $s shared: finished before"; return
  fi
  progress "seed $s shared: $left windows to fly"
  nice -n "$NICE" "$UABS" live "$PRESET" --state "$state" --ranks 3 \
    --sumocfg "${CFGS[0]},${CFGS[1]},${CFGS[2]}" --seed "$s" --windows "$left" \
    --set live.synchronous=true "${EXTRA[@]}" >>"$OUT/logs/shared_seed_$s.log" 2>&1 \
    || { echo "multi_city_study: seed $s shared failed, see $OUT/logs/shared_seed_$s.log" >&2; exit 1; }
  for r in 0 1 2; do keep "$state/rank_$r"; done
  DONE_UNITS=$(( DONE_UNITS + 3 )) RUN_UNITS=$(( RUN_UNITS + 3 ))
}

run_alone() {
  local s=$1 r=$2 city=${CITIES[$2]} state="$OUT/alone/seed_$1/${CITIES[$2]}" n left
  n=$(flown "$state"); left=$(( WINDOWS - n ))
  if [ "$left" -le 0 ]; then
    keep "$state"
    DONE_UNITS=$(( DONE_UNITS + 1 )); progress "seed $s $city alone: finished before"; return
  fi
  progress "seed $s $city alone (seed $(( s + r ))): $left windows to fly"
  nice -n "$NICE" "$UABS" live "$PRESET" --state "$state" --sumocfg "${CFGS[$r]}" --seed $(( s + r )) \
    --windows "$left" --backend traci --set live.synchronous=true "${EXTRA[@]}" \
    >>"$OUT/logs/alone_seed_${s}_$city.log" 2>&1 \
    || { echo "multi_city_study: seed $s $city alone failed, see $OUT/logs/alone_seed_${s}_$city.log" >&2; exit 1; }
  keep "$state"
  DONE_UNITS=$(( DONE_UNITS + 1 )) RUN_UNITS=$(( RUN_UNITS + 1 ))
}

for (( s = 0; s < SEEDS; s++ )); do
  run_shared "$s"
  for r in 0 1 2; do run_alone "$s" "$r"; done
done
progress "all seeds flown"
echo "multi_city_study: $OUT ($SEEDS seeds x $WINDOWS windows); table: python3 $ROOT/tools/multi_city_table.py $OUT"
