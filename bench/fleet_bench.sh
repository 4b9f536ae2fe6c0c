#!/usr/bin/env bash
# The fleet loop's cost against U, from one run: SUMO stepping (libsumo) plus the fleet's
# world step with U = 1, 2, 4, 8 UABS flying a reference policy (random, greedy), against
# the plain `sumo` binary stepping the same scenario (issue 21's goal: U = 4 at most 1.2x
# plain sumo on Bologna).
#
#   bash bench/fleet_bench.sh [STEPS] [ROUNDS]
#
# Scenarios: Bologna joined (../shared/scenarios/bologna/joined/run.sumocfg, or
# $UABS_BOLOGNA_DIR/joined/run.sumocfg; skipped with a message when absent) and the bundled
# sumo_scenarios/default. Two kinds of ground users: 30 synthetic GUEs among the traffic
# (the paper's task) and every vehicle (penetration 1, the stress case). An episode = SUMO
# start + STEPS (300) steps + close. Each run is a separate process, run round-robin ROUNDS
# (5) times; medians of wall and CPU time are reported (bench/fleet_bench.py). Needs the
# build (bench_fleet_step) and python3.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${UABS_BUILD_DIR:-$ROOT/build}"
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
BOLOGNA="${UABS_BOLOGNA_DIR:-$ROOT/../shared/scenarios/bologna}/joined/run.sumocfg"
DEFAULT="$ROOT/sumo_scenarios/default/default.sumocfg"
STEPS="${1:-300}"
ROUNDS="${2:-5}"
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
[ -x "$BUILD/bench/bench_fleet_step" ] || { echo "fleet_bench: $BUILD/bench/bench_fleet_step not built (cmake --build build --target bench_fleet_step)" >&2; exit 1; }
command -v sumo >/dev/null || { echo "fleet_bench: sumo is not installed" >&2; exit 1; }
CFGS=()
if [ -f "$BOLOGNA" ]; then CFGS+=("$BOLOGNA"); else echo "fleet_bench: $BOLOGNA is absent: Bologna skipped (tools/fetch_bologna.sh fetches it)" >&2; fi
CFGS+=("$DEFAULT")
OUT="$(mktemp -d)"
trap 'rm -rf "$OUT"' EXIT
for k in "${!CFGS[@]}"; do
  mkdir -p "$OUT/$k"
  "$PY" "$ROOT/bench/fleet_bench.py" "$BUILD" "${CFGS[$k]}" "$STEPS" "$ROUNDS" "$OUT/$k"
  echo
done
