#!/usr/bin/env bash
# Episode-time ratios of the SUMO traffic sources, from one run:
#   libsumo (embedded) vs the plain `sumo` binary on the same configuration,
#   TraCI vs libsumo, replay vs live, and the same loop written in Python with traci
#   (per-vehicle getters, and subscriptions): what a user would otherwise write.
#
#   bash bench/sumo_bench.sh [SUMOCFG] [STEPS] [ROUNDS]
#
# SUMOCFG defaults to ../shared/scenarios/bologna/joined/run.sumocfg (or
# $UABS_BOLOGNA_DIR/joined/run.sumocfg), else the default scenario. An episode = reset +
# STEPS (300) steps reading every vehicle's position. Each kind of run is a separate
# process, run round-robin ROUNDS (5) times; medians of wall and CPU time are reported
# (bench/sumo_bench.py). Needs the build (bench_sumo_episode) and python3.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${UABS_BUILD_DIR:-$ROOT/build}"
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
BOLOGNA="${UABS_BOLOGNA_DIR:-$ROOT/../shared/scenarios/bologna}/joined/run.sumocfg"
if [ $# -ge 1 ]; then CFG="$1"; elif [ -f "$BOLOGNA" ]; then CFG="$BOLOGNA"; else CFG="$ROOT/sumo_scenarios/default/default.sumocfg"; fi
STEPS="${2:-300}"
ROUNDS="${3:-5}"
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
[ -x "$BUILD/bench/bench_sumo_episode" ] || { echo "sumo_bench: $BUILD/bench/bench_sumo_episode not built (cmake --build build --target bench_sumo_episode)" >&2; exit 1; }
command -v sumo >/dev/null || { echo "sumo_bench: sumo is not installed" >&2; exit 1; }
OUT="$(mktemp -d)"
trap 'rm -rf "$OUT"' EXIT
"$PY" "$ROOT/bench/sumo_bench.py" "$ROOT" "$BUILD" "$CFG" "$STEPS" "$ROUNDS" "$OUT"
