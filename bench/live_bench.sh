#!/usr/bin/env bash
# `uabs live` against its goals, from one run, at full penetration (every vehicle a GUE):
#   1. live-loop latency per step (median, p99), embedded (libsumo) and TraCI;
#   2. the learner's seconds per window against the window length T (goal: <= T/20),
#      with the default methods (deployed + shadows) and the default N episodes;
#   3. the unpaced real-time factor of the live loop and its ratio to the plain `sumo`
#      binary on the same configuration, SUMO seed and simulated span (goal: <= 1.15x),
#      with the learner running beside the loop and with minimal learning (no shadows,
#      1 episode) to isolate the loop's own overhead.
#
#   bash bench/live_bench.sh [SUMOCFG] [WINDOWS] [T]
#
# SUMOCFG defaults to ../shared/scenarios/bologna/joined/run.sumocfg (or
# $UABS_BOLOGNA_DIR/joined/run.sumocfg), else the default scenario; WINDOWS = 3, T = 300.
# The binary is $UABS_BIN (default build/uabs); a preset can be given in
# $UABS_LIVE_PRESET (default: uabs's own). $LIVE_BENCH_ROUNDS (1) pairs of plain sumo runs
# follow every uabs run; each uabs kind runs $LIVE_BENCH_UABS_ROUNDS (1) times; medians.
# Goals missed are printed, not failed: the exit status is non-zero only on errors. Needs
# sumo and python3 (bench/live_bench.py); see docs/live_bench.md. The machine is shared:
# run it as `nice -n 5 bash bench/live_bench.sh`.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
UABS_BIN="${UABS_BIN:-$ROOT/build/uabs}"
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
BOLOGNA="${UABS_BOLOGNA_DIR:-$ROOT/../shared/scenarios/bologna}/joined/run.sumocfg"
if [ $# -ge 1 ] && [ -n "$1" ]; then CFG="$1"; elif [ -f "$BOLOGNA" ]; then CFG="$BOLOGNA"; else CFG="$ROOT/sumo_scenarios/default/default.sumocfg"; fi
WINDOWS="${2:-3}"
T="${3:-300}"
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
[ -x "$UABS_BIN" ] || { echo "live_bench: $UABS_BIN is not an executable (build uabs or set UABS_BIN)" >&2; exit 1; }
[ -f "$CFG" ] || { echo "live_bench: no such configuration: $CFG" >&2; exit 1; }
command -v sumo >/dev/null || { echo "live_bench: sumo is not installed" >&2; exit 1; }
OUT="$(mktemp -d "${TMPDIR:-/tmp}/live_bench.XXXXXX")"
trap 'rm -rf "$OUT"' EXIT
"$PY" "$ROOT/bench/live_bench.py" "$UABS_BIN" "$(realpath "$CFG")" "$WINDOWS" "$T" "$OUT" "${UABS_LIVE_PRESET:-}"
