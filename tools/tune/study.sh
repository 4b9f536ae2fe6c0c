#!/usr/bin/env bash
# Issue 19's tuning study on this machine's private Slurm cluster (tools/slurm/local_cluster.sh):
#   bash tools/tune/study.sh STUDY_DIR [SPACE_NAME...]      (default: toy urban)
# Starts the cluster in STUDY_DIR/cluster (its daemons and so its jobs at nice 10, so that
# interactive work keeps the cores), submits every unfinished trial of tools/tune/<name>.json
# as one job array per space (tools/tune.py --slurm, seeds 100-102), and every 60 s writes
# tools/tune.py --status and --collect for each; the scored trials are copied to
# docs/results/tune/<name>/ (trials.jsonl, winners.json). Stops its cluster when every trial
# is done (or on Ctrl-C). Running it again resumes: finished trials are kept.
# UABS_BIN: the binary the trials run (default build/uabs; copy it first if you rebuild).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
dir="$(mkdir -p "${1:?usage: study.sh STUDY_DIR [SPACE...]}" && cd "$1" && pwd)"
shift
spaces=("$@")
[ ${#spaces[@]} -gt 0 ] || spaces=(toy urban)
UABS_BIN="${UABS_BIN:-$ROOT/build/uabs}"
# shellcheck source=../slurm/local_cluster.sh
source "$ROOT/tools/slurm/local_cluster.sh"
local_cluster_usable || exit 2
trap local_cluster_stop EXIT
trap 'exit 1' INT TERM HUP
renice -n 10 $$ >/dev/null
local_cluster_start "$dir/cluster"
for s in "${spaces[@]}"; do
  /usr/bin/python3 "$ROOT/tools/tune.py" "$ROOT/tools/tune/$s.json" --study "$dir/$s" --bin "$UABS_BIN" --slurm
done
while :; do
  left=0
  for s in "${spaces[@]}"; do
    /usr/bin/python3 "$ROOT/tools/tune.py" "$ROOT/tools/tune/$s.json" --study "$dir/$s" --status | sed "s/^/[$s] /"
    /usr/bin/python3 "$ROOT/tools/tune.py" "$ROOT/tools/tune/$s.json" --study "$dir/$s" --collect >/dev/null
    mkdir -p "$ROOT/docs/results/tune/$s"
    cp "$dir/$s/trials.jsonl" "$dir/$s/winners.json" "$ROOT/docs/results/tune/$s/"
  done
  # Not `squeue | grep -q .`: under pipefail grep's early exit fails the pipeline (SIGPIPE
  # to squeue) and ended the study with trials queued; a failing squeue just waits.
  if q="$(squeue -h 2>/dev/null)"; then [ -n "$q" ] || break; fi
  sleep 60
done
unfinished=0
for s in "${spaces[@]}"; do
  line="$(/usr/bin/python3 "$ROOT/tools/tune.py" "$ROOT/tools/tune/$s.json" --study "$dir/$s" --status)"
  case "$line" in *" failed "*) unfinished=1; echo "study: [$s] $line" ;; esac
done
[ "$unfinished" = 0 ] || { echo "study: the queue is empty but some trials failed (above); run study.sh again to retry them"; exit 1; }
echo "study: every trial finished"
