#!/usr/bin/env bash
# `uabs live` with a fleet (docs/live.md, "A fleet"), from one run: the learner's seconds per
# window against U = 1, 2, 4 UABS with every shadow method (issue 21's goal: at U = 4 at most
# T/10, a tenth of the window's real-time length), per learning method, and the ratio to U = 1.
#
#   bash bench/fleet_live_bench.sh [WINDOWS] [ROUNDS]
#
# Scenarios: the bundled sumo_scenarios/default (preset urban) and, when present, Bologna
# joined (../shared/scenarios/bologna/joined/run.sumocfg or $UABS_BOLOGNA_DIR/joined/run.sumocfg;
# preset urban-bologna; skipped with a message when absent). The preset's T, N and shadows,
# live.synchronous = true, WINDOWS = 4 (window 0 counted apart), ROUNDS = 1. The binary is
# $UABS_BIN (default build/uabs). Prints Markdown tables (bench/fleet_live_bench.py); a goal
# missed is printed, not failed. Needs sumo and python3.
set -euo pipefail
BENCH=fleet_live_bench
. "$(dirname "${BASH_SOURCE[0]}")/live_env.sh"
BOLOGNA="${UABS_BOLOGNA_DIR:-$ROOT/../shared/scenarios/bologna}/joined/run.sumocfg"
RUNS=("urban $ROOT/sumo_scenarios/default/default.sumocfg")
if [ -f "$BOLOGNA" ]; then RUNS+=("urban-bologna $(realpath "$BOLOGNA")"); else echo "fleet_live_bench: $BOLOGNA is absent: Bologna skipped (tools/fetch_bologna.sh fetches it)" >&2; fi
OUT="$(mktemp -d "${TMPDIR:-/tmp}/fleet_live_bench.XXXXXX")"
trap 'rm -rf "$OUT"' EXIT
for k in "${!RUNS[@]}"; do
  read -r PRESET CFG <<<"${RUNS[$k]}"
  mkdir -p "$OUT/$k"
  "$PY" "$ROOT/bench/fleet_live_bench.py" "$UABS_BIN" "$CFG" "$PRESET" "${1:-4}" "${2:-1}" "$OUT/$k" "$COMMIT"
  echo
done
