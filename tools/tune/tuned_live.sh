#!/usr/bin/env bash
# Issue 19's online study with the tuned settings: `uabs live` over the Bologna day stream of
# tools/live_study.sh (five hours of Bologna joined's own demand from 6:00, preset
# urban-bologna, 50 windows of 300 s, synchronous), seeds 0-9, every learner deployed in a
# run of its own with the settings of its best trial (tools/tune.py --winner-set over
# docs/results/tune/urban: the live mode runs one configuration for all its methods, so
# learners with different tuned settings cannot share a run), and one run of the
# references (hover deployed, greedy, random and centroid as shadows). Runs of one seed fly
# the same windows (the traffic, the ground users and the window cuts depend on the seed
# only), so they are paired by seed and window (tools/tuned_live_table.py).
#
#   bash tools/tune/tuned_live.sh OUT [ARCHIVE]      (ARCHIVE: docs/results/tuned/live)
#
# Environment: LEARNERS (default: the six of tools/tune/tuned_runs.sh), SEEDS ("0 ... 9"),
# WINDOWS (50), UABS_BIN (build/uabs), UABS_BOLOGNA_DIR. A finished run's small logs
# (live.json, live/windows|tasks|run.jsonl, methods.json) are kept in
# ARCHIVE/<learner>/seed_<s>/ (references: ARCHIVE/references/...); a run kept there is not
# run again, so the study resumes on another machine from a clone.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
OUT="${1:?usage: tuned_live.sh OUT [ARCHIVE]}"
ARCHIVE="${2:-$ROOT/docs/results/tuned/live}"
UABS="${UABS_BIN:-$ROOT/build/uabs}"
BOLOGNA="${UABS_BOLOGNA_DIR:-$ROOT/../shared/scenarios/bologna}/joined/run.sumocfg"
LEARNERS="${LEARNERS:-comps-ppo transfer-ppo conventional-ppo comps-reinforce transfer-reinforce conventional-reinforce}"
SEEDS="${SEEDS:-0 1 2 3 4 5 6 7 8 9}"
WINDOWS="${WINDOWS:-50}"
SPEC="$ROOT/tools/tune/urban.json"
STUDY="$ROOT/docs/results/tune/urban"
[ -f "$BOLOGNA" ] || { echo "tuned_live: Bologna joined not found at $BOLOGNA" >&2; exit 1; }
# shellcheck source=../live_runs.sh
source "$ROOT/tools/live_runs.sh"
mkdir -p "$OUT" "$ARCHIVE"
live_day_stream "$OUT" "$BOLOGNA"

# run_one NAME SEED SETS...: one run unless kept in the archive.
run_one() {
  local name=$1 s=$2
  shift 2
  live_run_kept "tuned_live: $name" "$OUT/$name/seed_$s" "$ARCHIVE/$name/seed_$s" "$OUT/$name/seed_$s.log" \
    "$WINDOWS" "$UABS" "$s" "$@"
}

declare -A SETS
for learner in $LEARNERS; do
  winner="$(/usr/bin/python3 "$ROOT/tools/tune.py" "$SPEC" --study "$STUDY" --winner-set "$learner")" \
    || { echo "tuned_live: no winner of $learner in $STUDY" >&2; exit 1; }
  sets="--set live.deployed=${learner%%-*} --set live.shadows=[]"
  while IFS= read -r kv; do [ -n "$kv" ] && sets+=" --set $kv"; done <<< "$winner"
  SETS[$learner]="$sets"
done
names=(references $LEARNERS)
is_kept() { live_is_kept "$ARCHIVE/$1/seed_$2" "$WINDOWS"; }
live_eta_archive "$ARCHIVE" "$WINDOWS"  # every kept run's wall time gives the ETA
left=()  # the learners of the runs still to fly, in order
for s in $SEEDS; do
  for name in "${names[@]}"; do
    is_kept "$name" "$s" || left+=("$name")
  done
done
total=$(( ${#names[@]} * $(wc -w <<< "$SEEDS") )) done_runs=$((total - ${#left[@]}))
for s in $SEEDS; do
  for name in "${names[@]}"; do
    is_kept "$name" "$s" && continue
    echo "tuned_live: [$done_runs/$total] $name seed $s (ETA of the rest: $(live_eta "${left[@]}"))"
    if [ "$name" = references ]; then
      run_one references "$s" --set live.deployed=hover --set 'live.shadows=["greedy","random","centroid"]'
    else
      # shellcheck disable=SC2086
      run_one "$name" "$s" ${SETS[$name]}
    fi
    live_eta_add "$name" "$(live_wall "$ARCHIVE/$name/seed_$s")"
    left=("${left[@]:1}"); done_runs=$((done_runs + 1))
  done
done
echo "tuned_live: $done_runs of $total runs kept in $ARCHIVE"
python3 "$ROOT/tools/tuned_live_table.py" "$ARCHIVE" --from-window 10 --out "$ARCHIVE/summary.md"
