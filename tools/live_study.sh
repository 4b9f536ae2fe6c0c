#!/usr/bin/env bash
# The online study of docs/results.md ("Online on Bologna"): `uabs live` over a day-long
# stream made from Bologna joined's own demand, one run per seed, then the summary and the
# figure.
#
#   bash tools/live_study.sh [OUT]        # default OUT: runs/live-bologna
#
# Environment: SEEDS (default "0 1 2 3 4 5 6 7 8 9"), WINDOWS (50), JOBS (parallel runs, 2),
# UABS_BIN (build/uabs), UABS_BOLOGNA_DIR (../shared/scenarios/bologna), SET (extra
# "--set key=value" options for every run). The runs are synchronous (live.synchronous =
# true: each window's handover before the next window), so every number can be re-made
# exactly; a run that stopped resumes where it was (its state folder is kept).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="${1:-$ROOT/runs/live-bologna}"
UABS="${UABS_BIN:-$ROOT/build/uabs}"
BOLOGNA="${UABS_BOLOGNA_DIR:-$ROOT/../shared/scenarios/bologna}/joined/run.sumocfg"
SEEDS="${SEEDS:-0 1 2 3 4 5 6 7 8 9}"
WINDOWS="${WINDOWS:-50}"
JOBS="${JOBS:-2}"
[ -f "$BOLOGNA" ] || { echo "live_study: Bologna joined not found at $BOLOGNA" >&2; exit 1; }
mkdir -p "$OUT"
# 5 hours from 6:00 of the default daily profile (morning peak at 8:00), seed 1: 45175 vehicles.
# shellcheck source=live_runs.sh
source "$ROOT/tools/live_runs.sh"
live_day_stream "$OUT" "$BOLOGNA"
run_seed() {
  local s=$1 state="$OUT/seed_$1"
  local done_windows=0
  [ -f "$state/live/windows.jsonl" ] && done_windows=$(wc -l < "$state/live/windows.jsonl")
  local left=$((WINDOWS - done_windows))
  [ "$left" -gt 0 ] || return 0
  "$UABS" live urban-bologna --state "$state" --sumocfg "$OUT/day/day.sumocfg" --seed "$s" --windows "$left" \
    --set live.synchronous=true ${SET:-} > "$OUT/seed_$s.log" 2>&1
}
export -f run_seed
export OUT UABS WINDOWS SET
printf "%s\n" $SEEDS | xargs -P "$JOBS" -I{} bash -c 'run_seed {}'
STATES=()
for s in $SEEDS; do STATES+=("$OUT/seed_$s"); done
python3 "$ROOT/tools/live_summary.py" "${STATES[@]}" --from-window 10 --out "$OUT/summary.md"
python3 "$ROOT/tools/live_summary.py" "${STATES[@]}" --from-window 0 --max-users 30 --out "$OUT/summary_max30.md"
/usr/bin/python3 "$ROOT/tools/plot_live.py" "${STATES[@]}" --out "$ROOT/docs/figures/live_bologna"
