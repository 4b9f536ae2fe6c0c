#!/usr/bin/env bash
# What the online studies share (sourced by tools/live_study.sh, tools/fleet_live_study.sh,
# tools/tune/tuned_live.sh over the Bologna day stream, and tools/multi_city_study.sh):
#
#   live_day_stream OUT BOLOGNA_SUMOCFG   OUT/day/day.sumocfg: five hours of Bologna joined's own
#                                         demand from 6:00 (tools/make_day_scenario.py, seed 1),
#                                         the stream of tools/live_study.sh; made once
#   live_lines FILE                       its lines (0 when absent)
#   live_is_kept KEPT WINDOWS             whether KEPT holds WINDOWS windows of a run already
#   live_run_kept NAME STATE KEPT LOG WINDOWS UABS SEED ARGS...
#                                         one `uabs live urban-bologna` run in STATE for the
#                                         windows it still lacks (synchronous, --seed SEED,
#                                         ARGS as more options), unless KEPT holds WINDOWS of
#                                         its windows already; then its small logs into KEPT,
#                                         and once KEPT holds them all, live_prune STATE
#   live_keep STATE KEPT                  a run's small logs (live.json, live/windows|tasks|
#                                         run.jsonl, live/methods.json) into KEPT
#   live_prune STATE                      a finished run's learner state (checkpoint.json,
#                                         checkpoints/, store/: GBs for a fleet) removed, unless
#                                         LIVE_KEEP_STATE=1; `uabs live` refuses to go on with
#                                         such a folder (a longer run starts a new one)
#   live_wall KEPT                        the wall seconds a kept run took over all its restarts:
#                                         its windows' flights and its learner's windows
#                                         (windows.jsonl wall_s, tasks.jsonl learner_s; a run
#                                         killed by a signal has no end line), 0 when unknown
#   live_eta_add KIND SECONDS             one finished run of KIND (a configuration, a learner)
#   live_eta_archive ARCHIVE WINDOWS      every run kept in ARCHIVE/<KIND>/seed_<s>/, whichever
#                                         seeds this process flies (another process's included)
#   live_eta KIND...                      the ETA of runs of these kinds: each at its kind's
#                                         mean so far, else at the mean over every kind

live_day_stream() {
  local root
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  [ -f "$1/day/day.sumocfg" ] || python3 "$root/tools/make_day_scenario.py" "$2" --out "$1/day" \
    --hours 5 --start-hour 6 --seed 1
}

live_lines() { [ -f "$1" ] && wc -l < "$1" || echo 0; }

live_is_kept() { [ "$(live_lines "$1/live/windows.jsonl")" -ge "$2" ]; }

live_run_kept() {
  local name=$1 state=$2 kept=$3 log=$4 windows=$5 uabs=$6 seed=$7
  shift 7
  if ! live_is_kept "$kept" "$windows"; then
    local left=$((windows - $(live_lines "$state/live/windows.jsonl")))
    if [ "$left" -gt 0 ]; then
      mkdir -p "$(dirname "$log")"
      "$uabs" live urban-bologna --state "$state" --sumocfg "$(dirname "$(dirname "$state")")/day/day.sumocfg" \
        --seed "$seed" --windows "$left" --set live.synchronous=true "$@" > "$log" 2>&1 \
        || { echo "$name seed $seed failed (see $log)" >&2; return 1; }
    fi
    live_keep "$state" "$kept"
  fi
  if live_is_kept "$kept" "$windows"; then live_prune "$state"; fi
}

live_prune() {
  [ "${LIVE_KEEP_STATE:-0}" = 1 ] && return 0
  rm -rf "$1/checkpoint.json" "$1/checkpoints" "$1/store"
}

live_keep() {
  local f
  mkdir -p "$2/live"
  cp "$1/live.json" "$2/"
  for f in windows.jsonl tasks.jsonl run.jsonl methods.json; do
    if [ -f "$1/live/$f" ]; then cp "$1/live/$f" "$2/live/"; fi
  done
}

live_wall() {
  python3 -c '
import json, sys
t = 0.0
for name, key in (("windows.jsonl", "wall_s"), ("tasks.jsonl", "learner_s")):
    try:
        lines = open(sys.argv[1] + "/live/" + name).readlines()
    except OSError:
        continue
    for line in lines:
        try:
            j = json.loads(line)
            t += float(j.get(key, 0) or 0)
        except (ValueError, TypeError, AttributeError):
            continue
print(int(t))' "$1" 2>/dev/null || echo 0
}

declare -gA LIVE_ETA_S=() LIVE_ETA_N=()
live_eta_add() {
  [ "${2:-0}" -gt 0 ] || return 0
  LIVE_ETA_S[$1]=$(( ${LIVE_ETA_S[$1]:-0} + $2 )); LIVE_ETA_N[$1]=$(( ${LIVE_ETA_N[$1]:-0} + 1 ))
}

live_eta_archive() {
  local kept
  for kept in "$1"/*/seed_*; do
    if live_is_kept "$kept" "$2"; then live_eta_add "$(basename "$(dirname "$kept")")" "$(live_wall "$kept")"; fi
  done
}

live_eta() {
  local k s=0 n=0 total=0
  for k in "${!LIVE_ETA_S[@]}"; do s=$((s + LIVE_ETA_S[$k])); n=$((n + LIVE_ETA_N[$k])); done
  [ "$n" -gt 0 ] || { echo unknown; return; }
  for k in "$@"; do
    if [ "${LIVE_ETA_N[$k]:-0}" -gt 0 ]; then total=$((total + LIVE_ETA_S[$k] / LIVE_ETA_N[$k]))
    else total=$((total + s / n)); fi
  done
  echo "$((total / 60)) min, from $n finished runs"
}
