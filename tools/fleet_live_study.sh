#!/usr/bin/env bash
# The fleet study of docs/results.md ("A fleet over Bologna"): `uabs live` over the same
# day-long Bologna stream as tools/live_study.sh (five hours of Bologna joined's own demand
# from 6:00), one run per (fleet configuration, seed), then the table.
#
#   bash tools/fleet_live_study.sh OUT [ARCHIVE]
#
# A configuration is U:MODE (fleet.size and fleet.learning; U = 1 is live_study.sh's one
# UABS). Every run is preset urban-bologna with CoMPS deployed and the default shadows
# (transfer RL, conventional RL and the references, in their fleet forms for U > 1), UABS at
# least FLEET_SEPARATION m apart, synchronous (every number re-makes bit for bit).
# Environment: CONFIGS (default "1:independent 2:independent 4:independent 4:pooled
# 4:federated"), SEEDS ("0 1 2 3 4 5 6 7 8 9"), WINDOWS (50), FLEET_SEPARATION (100),
# UABS_BIN (build/uabs), UABS_BOLOGNA_DIR (../shared/scenarios/bologna), SET (extra --set
# options for every run). Runs go seed by seed through the configurations (every finished
# seed is a complete paired row). A finished run's logs (live.json, live/*.jsonl without the
# episodes, methods.json) are copied to ARCHIVE/<U>-<MODE>/seed_<s>/ (default
# docs/results/fleet/runs): a run archived there is not run again, so a study resumes on
# another machine from the archive alone; a run that stopped resumes from its state folder.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="${1:?usage: fleet_live_study.sh OUT [ARCHIVE]}"
ARCHIVE="${2:-$ROOT/docs/results/fleet/runs}"
UABS="${UABS_BIN:-$ROOT/build/uabs}"
BOLOGNA="${UABS_BOLOGNA_DIR:-$ROOT/../shared/scenarios/bologna}/joined/run.sumocfg"
CONFIGS="${CONFIGS:-1:independent 2:independent 4:independent 4:pooled 4:federated}"
SEEDS="${SEEDS:-0 1 2 3 4 5 6 7 8 9}"
WINDOWS="${WINDOWS:-50}"
SEPARATION="${FLEET_SEPARATION:-100}"
[ -f "$BOLOGNA" ] || { echo "fleet_live_study: Bologna joined not found at $BOLOGNA" >&2; exit 1; }
# shellcheck source=live_runs.sh
source "$ROOT/tools/live_runs.sh"
mkdir -p "$OUT" "$ARCHIVE"
live_day_stream "$OUT" "$BOLOGNA"

# run_one U MODE SEED: one run unless kept in the archive.
run_one() {
  local U=$1 mode=$2 s=$3 fleet=()
  [ "$U" -gt 1 ] && fleet=(--set "fleet.size=$U" --set "fleet.min_separation=$SEPARATION" --set "fleet.learning=$mode")
  # shellcheck disable=SC2086
  live_run_kept "fleet_live_study: U = $U $mode" "$OUT/$U-$mode/seed_$s" "$ARCHIVE/$U-$mode/seed_$s" \
    "$OUT/$U-$mode/seed_$s.log" "$WINDOWS" "$UABS" "$s" "${fleet[@]}" ${SET:-}
}

runs=()
for s in $SEEDS; do for c in $CONFIGS; do runs+=("${c%%:*} ${c#*:} $s"); done; done
is_kept() { live_is_kept "$ARCHIVE/$1/seed_$2" "$WINDOWS"; }
live_eta_archive "$ARCHIVE" "$WINDOWS"  # every kept run's wall time gives the ETA
left=()  # the configurations of the runs still to fly, in order
for r in "${runs[@]}"; do
  read -r U mode s <<< "$r"
  is_kept "$U-$mode" "$s" || left+=("$U-$mode")
done
total=${#runs[@]} done_runs=$((${#runs[@]} - ${#left[@]}))
for r in "${runs[@]}"; do
  read -r U mode s <<< "$r"
  is_kept "$U-$mode" "$s" && continue
  echo "fleet_live_study: [$done_runs/$total] U = $U $mode seed $s (ETA of the rest: $(live_eta "${left[@]}"))"
  run_one "$U" "$mode" "$s"
  live_eta_add "$U-$mode" "$(live_wall "$ARCHIVE/$U-$mode/seed_$s")"
  left=("${left[@]:1}"); done_runs=$((done_runs + 1))
done
echo "fleet_live_study: $done_runs of $total runs archived in $ARCHIVE"
python3 "$ROOT/tools/fleet_live_table.py" "$ARCHIVE" --from-window 10 --out "$ARCHIVE/../summary.md"
/usr/bin/python3 "$ROOT/tools/plot_fleet_live.py" "$ARCHIVE" --out "$ROOT/docs/figures/fleet_live"
