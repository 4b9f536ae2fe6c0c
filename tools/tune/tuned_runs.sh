#!/usr/bin/env bash
# Issue 19's evaluation with the tuned settings: seeds 0-9 of each cell, every learner with
# the settings of its best trial (tools/tune.py --winner-set over docs/results/tune/<space>),
# the references beside them, held-out evaluation on (heldout.tasks = 5):
#   bash tools/tune/tuned_runs.sh OUT [CELL...]     (default: toy urban urban-bologna urban-conflicting)
# The toy cell takes the toy study's winners, the three urban cells the urban study's (the
# settings are tuned on seeds 100-102 of the synthetic urban preset only; no cell's seeds 0-9
# are seen by the tuning). OUT/<cell>/<learner>/ is a `uabs experiment` run folder per
# learner, OUT/<cell>/references/ the hover, greedy, random and centroid runs, and for the
# urban cell OUT/urban/paper/: conventional, transfer and CoMPS with the paper's own settings
# (preset urban-paper, the same tasks; tools/tuned_table.py shows them beside the tuned
# learners). Resumable: a finished folder (summary.json) is kept, an unfinished one resumes
# (uabs experiment resumes pairs). UABS_BIN: the binary (default build/uabs). Each run prints its own progress and ETA.
# A folder is also kept small in ARCHIVE/<cell>/<learner>.tar.xz (default
# docs/results/tuned/runs): its top-level files (configuration, summary once finished) and
# every finished pair's done.json, tasks.jsonl and heldout.jsonl; not the episodes,
# traces, stores or initialisations. A folder that is not in OUT but in the archive is
# unpacked from it, and `uabs experiment` resumes it (finished pairs are kept): the runs
# resume on another machine from a clone. `tuned_runs.sh --keep OUT` refreshes the
# archive of every folder under OUT now (the pairs finished so far), e.g. before a
# session ends.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${1:?usage: tuned_runs.sh OUT [CELL...]}"
shift
cells=("$@")
[ ${#cells[@]} -gt 0 ] || cells=(toy urban urban-bologna urban-conflicting)
UABS_BIN="${UABS_BIN:-$ROOT/build/uabs}"
LEARNERS=(conventional-reinforce transfer-reinforce comps-reinforce conventional-ppo transfer-ppo comps-ppo)
common=(--seeds 10 --set heldout.tasks=5)

ARCHIVE="${ARCHIVE:-$ROOT/docs/results/tuned/runs}"

keep() {  # keep FOLDER: its small files into ARCHIVE/<cell>/<learner>.tar.xz
  local folder="$1" cell name kept files=()
  cell="$(basename "$(dirname "$folder")")"; name="$(basename "$folder")"; kept="$ARCHIVE/$cell/$name.tar.xz"
  [ -d "$folder" ] || return 0
  while IFS= read -r f; do files+=("$name/${f#"$folder"/}"); done < <(
    find "$folder" -maxdepth 1 -type f; find "$folder/heldout" -maxdepth 1 -type f -name '*.json' 2>/dev/null
    for done_file in "$folder"/*/seed_*/done.json; do
      [ -f "$done_file" ] || continue
      for f in done.json tasks.jsonl heldout.jsonl; do [ -f "$(dirname "$done_file")/$f" ] && echo "$(dirname "$done_file")/$f"; done
    done)
  mkdir -p "$(dirname "$kept")"
  tar -cJf "$kept.tmp" -C "$(dirname "$folder")" "${files[@]}" && mv "$kept.tmp" "$kept"
}

if [ "$out" = "--keep" ]; then
  [ ${#cells[@]} -eq 1 ] || { echo "usage: tuned_runs.sh --keep OUT" >&2; exit 2; }
  for folder in "${cells[0]}"/*/*/; do keep "${folder%/}"; echo "tuned_runs: kept ${folder%/}"; done
  exit 0
fi

run() {  # run FOLDER ARGS...: one experiment unless it finished (here or in the archive)
  local folder="$1"; shift
  local kept="$ARCHIVE/$(basename "$(dirname "$folder")")/$(basename "$folder").tar.xz"
  if [ ! -e "$folder" ] && [ -f "$kept" ]; then
    mkdir -p "$(dirname "$folder")"
    tar -xJf "$kept" -C "$(dirname "$folder")"
    echo "tuned_runs: $folder unpacked from $kept"
  fi
  if [ -f "$folder/summary.json" ] && [ -f "$kept" ] && [[ "$(tar -tJf "$kept")" == *"$(basename "$folder")/summary.json"* ]]; then
    echo "tuned_runs: $folder done"
    return 0
  fi
  if [ ! -f "$folder/summary.json" ]; then
    mkdir -p "$(dirname "$folder")"
    echo "tuned_runs: $folder"
    "$UABS_BIN" experiment "$@" --out "$folder"
  fi
  keep "$folder"
  echo "tuned_runs: $folder done, kept in $kept"
}

for cell in "${cells[@]}"; do
  space=urban
  [ "$cell" = toy ] && space=toy
  spec="$ROOT/tools/tune/$space.json"
  for learner in "${LEARNERS[@]}"; do
    method="${learner%%-*}"
    # A learner without a scored trial stops here: with no --set options it would run the preset's
    # defaults (REINFORCE) under its tuned name. (A process substitution's failure escapes set -e.)
    winner="$(/usr/bin/python3 "$ROOT/tools/tune.py" "$spec" --study "$ROOT/docs/results/tune/$space" --winner-set "$learner")" \
      || { echo "tuned_runs: no winner of $learner in docs/results/tune/$space: collect its trials first" >&2; exit 1; }
    sets=()
    while IFS= read -r kv; do [ -n "$kv" ] && sets+=(--set "$kv"); done <<< "$winner"
    run "$out/$cell/$learner" "$cell" --methods "$method" "${common[@]}" "${sets[@]}"
  done
  run "$out/$cell/references" "$cell" --methods hover greedy random centroid "${common[@]}"
  [ "$cell" != urban ] || run "$out/$cell/paper" urban-paper --methods comps transfer conventional "${common[@]}"
done
echo "tuned_runs: every cell done"
echo "tuned_runs: the tables: python3 $ROOT/tools/tuned_table.py$(printf ' %q' "${cells[@]/#/$out/}")"
