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
BENCH=dist_bench
. "$(dirname "${BASH_SOURCE[0]}")/live_env.sh"
CFG="${1:-$ROOT/sumo_scenarios/default/default.sumocfg}"
[ -f "$CFG" ] || { echo "dist_bench: no such configuration: $CFG" >&2; exit 1; }
command -v mpirun >/dev/null || { echo "dist_bench: mpirun is not installed" >&2; exit 1; }
OUT="$(mktemp -d "${TMPDIR:-/tmp}/dist_bench.XXXXXX")"
trap 'rm -rf "$OUT"' EXIT
"$PY" "$ROOT/bench/dist_bench.py" "$UABS_BIN" "$(realpath "$CFG")" "${2:-6}" "${3:-60}" "${4:-5}" "${5:-3}" "$OUT" "$COMMIT"
