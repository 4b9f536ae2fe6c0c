#!/usr/bin/env bash
# `uabs live` over K ranks (docs/cluster.md, "uabs live over ranks"), from one run: the
# exchange of theta^0 after every window (bytes sent per rank, its wall seconds: median and
# max) next to the learner's seconds per window, the exchange's share of them and the wall
# time per window against K = 1 (issue 22). K = 1 (plain `uabs live`, no exchange; embedded
# and TraCI), K = 2 and 4 under `mpirun -np K` and in the serial mode `--ranks K`.
#
#   bash bench/dist_bench.sh [SUMOCFG] [WINDOWS] [T] [N] [ROUNDS]
#
# SUMOCFG defaults to the bundled sumo_scenarios/default/default.sumocfg (every rank the
# same scenario, its traffic by the seed + rank), WINDOWS = 6, T = 60 steps, N = 5
# episodes, ROUNDS = 3 (every kind that many times, round-robin; medians), preset urban,
# live.synchronous = true. The binary is $UABS_BIN (default build/uabs). Prints a Markdown
# table (bench/dist_bench.py); no timed assertion. Needs mpirun (OpenMPI), sumo, python3.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
UABS_BIN="${UABS_BIN:-$ROOT/build/uabs}"
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
CFG="${1:-$ROOT/sumo_scenarios/default/default.sumocfg}"
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
[ -x "$UABS_BIN" ] || { echo "dist_bench: $UABS_BIN is not an executable (build uabs or set UABS_BIN)" >&2; exit 1; }
[ -f "$CFG" ] || { echo "dist_bench: no such configuration: $CFG" >&2; exit 1; }
command -v mpirun >/dev/null || { echo "dist_bench: mpirun is not installed" >&2; exit 1; }
command -v sumo >/dev/null || { echo "dist_bench: sumo is not installed" >&2; exit 1; }
COMMIT="$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?')"
git -C "$ROOT" diff --quiet HEAD -- src include 2>/dev/null || COMMIT="$COMMIT (+ uncommitted changes)"
OUT="$(mktemp -d "${TMPDIR:-/tmp}/dist_bench.XXXXXX")"
trap 'rm -rf "$OUT"' EXIT
"$PY" "$ROOT/bench/dist_bench.py" "$UABS_BIN" "$(realpath "$CFG")" "${2:-6}" "${3:-60}" "${4:-5}" "${5:-3}" "$OUT" "$COMMIT"
