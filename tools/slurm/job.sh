#!/usr/bin/env bash
# The batch script of tools/slurm/experiment.sh (one of its three jobs):
#   job.sh UABS_BIN prepare|pair|summarize CONFIG RUN
# A pair job runs pair $SLURM_ARRAY_TASK_ID and returns at once if it is already done.
set -euo pipefail
[ $# -eq 4 ] || { echo "job.sh: expected UABS_BIN PHASE CONFIG RUN, got $#" >&2; exit 2; }
bin="$1"
phase="$2"
config="$3"
run="$4"
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"  # Debian's; a job started with --export=NONE has none
echo "job ${SLURM_JOB_ID:-?} on $(hostname): $phase ${SLURM_ARRAY_TASK_ID:-} $run" >&2
case "$phase" in
  prepare) exec "$bin" experiment "$config" --out "$run" --prepare ;;
  pair)
    [ -n "${SLURM_ARRAY_TASK_ID:-}" ] || { echo "job.sh: pair: no SLURM_ARRAY_TASK_ID" >&2; exit 2; }
    exec "$bin" experiment "$config" --out "$run" --pair "$SLURM_ARRAY_TASK_ID" ;;
  summarize) exec "$bin" experiment "$config" --out "$run" --summarize ;;
  *) echo "job.sh: unknown phase $phase" >&2; exit 2 ;;
esac
