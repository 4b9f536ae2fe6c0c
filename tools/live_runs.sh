#!/usr/bin/env bash
# What the online studies over the Bologna day stream share (sourced by tools/live_study.sh,
# tools/fleet_live_study.sh and tools/tune/tuned_live.sh):
#
#   live_day_stream OUT BOLOGNA_SUMOCFG   OUT/day/day.sumocfg: five hours of Bologna joined's own
#                                         demand from 6:00 (tools/make_day_scenario.py, seed 1),
#                                         the stream of tools/live_study.sh; made once
#   live_lines FILE                       its lines (0 when absent)
#   live_run_kept NAME STATE KEPT LOG WINDOWS UABS SEED ARGS...
#                                         one `uabs live urban-bologna` run in STATE for the
#                                         windows it still lacks (synchronous, --seed SEED,
#                                         ARGS as more options), unless KEPT holds WINDOWS of
#                                         its windows already; then its small logs (live.json,
#                                         live/windows|tasks|run.jsonl, methods.json) into KEPT

live_day_stream() {
  local root
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  [ -f "$1/day/day.sumocfg" ] || python3 "$root/tools/make_day_scenario.py" "$2" --out "$1/day" \
    --hours 5 --start-hour 6 --seed 1
}

live_lines() { [ -f "$1" ] && wc -l < "$1" || echo 0; }

live_run_kept() {
  local name=$1 state=$2 kept=$3 log=$4 windows=$5 uabs=$6 seed=$7 f
  shift 7
  [ "$(live_lines "$kept/live/windows.jsonl")" -ge "$windows" ] && return 0
  local left=$((windows - $(live_lines "$state/live/windows.jsonl")))
  if [ "$left" -gt 0 ]; then
    mkdir -p "$(dirname "$log")"
    "$uabs" live urban-bologna --state "$state" --sumocfg "$(dirname "$(dirname "$state")")/day/day.sumocfg" \
      --seed "$seed" --windows "$left" --set live.synchronous=true "$@" > "$log" 2>&1 \
      || { echo "$name seed $seed failed (see $log)" >&2; return 1; }
  fi
  mkdir -p "$kept/live"
  cp "$state/live.json" "$kept/"
  for f in windows.jsonl tasks.jsonl run.jsonl methods.json; do cp "$state/live/$f" "$kept/live/"; done
}
