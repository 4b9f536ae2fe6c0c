#!/usr/bin/env bash
# The held-out curves of issue 19's tuned runs, one figure per cell:
#   bash tools/tune/plot_tuned_heldout.sh OUT [FIGURES]
# OUT is the folder of tools/tune/tuned_runs.sh (OUT/<cell>/<learner>/, unpacked from
# docs/results/tuned/runs when absent: run tuned_runs.sh OUT first, which keeps finished
# folders and resumes nothing that is done). FIGURES defaults to docs/figures; each cell's
# figure is FIGURES/heldout_tuned_<cell>.png, one row of every tuned learner (colour: the
# learner, line style: its task phase), and for the urban cell a second row with the
# paper's own settings (OUT/urban/paper, preset urban-paper).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${1:?usage: plot_tuned_heldout.sh OUT [FIGURES]}"
figures="${2:-$ROOT/docs/figures}"
PY=/usr/bin/python3
LEARNERS=(comps-ppo comps-reinforce transfer-ppo transfer-reinforce conventional-ppo conventional-reinforce)
declare -A TITLE=(
  [toy]="Toy"
  [urban]="Urban (sumo_scenarios/default)"
  [urban-bologna]="Bologna joined"
  [urban-conflicting]="Conflicting urban tasks"
)
for cell in toy urban urban-bologna urban-conflicting; do
  dirs=()
  for l in "${LEARNERS[@]}"; do
    [ -f "$out/$cell/$l/config.json" ] || { echo "plot_tuned_heldout: $out/$cell/$l is missing (run tools/tune/tuned_runs.sh $out)" >&2; exit 1; }
    dirs+=("$out/$cell/$l")
  done
  rows=("$cell, tuned=$(IFS=,; echo "${dirs[*]}")")
  [ "$cell" != urban ] || [ ! -f "$out/urban/paper/config.json" ] || rows+=("urban-paper (the paper's settings)=$out/urban/paper")
  "$PY" "$ROOT/tools/plot_heldout.py" "${rows[@]}" --out "$figures/heldout_tuned_$cell.png" \
    --title "${TITLE[$cell]}, every learner at its tuned settings: packets on 5 held-out tasks after n episodes of its own task phase from its initialisation after stream task i (10 seeds)"
done
