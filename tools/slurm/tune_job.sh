#!/usr/bin/env bash
# The batch script of tools/tune.py --slurm: one trial per array task.
#   tune_job.sh UABS_BIN JOBS_FILE
# Array task i runs the trial folder on line i + 1 of JOBS_FILE (written by tune.py, one
# absolute folder per line): `uabs experiment FOLDER/config.json --out FOLDER/run`, which
# resumes a run that an earlier job left unfinished. FOLDER/timing.json records its start
# and end (tune.py --status's ETA). Nothing read from the file is evaluated by a shell.
set -euo pipefail
[ $# -eq 2 ] || { echo "tune_job.sh: expected UABS_BIN JOBS_FILE, got $#" >&2; exit 2; }
bin="$1"
jobs="$2"
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || { echo "tune_job.sh: no SLURM_ARRAY_TASK_ID" >&2; exit 2; }
folder="$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" -- "$jobs")"
[ -n "$folder" ] && [ -f "$folder/config.json" ] || { echo "tune_job.sh: no trial $SLURM_ARRAY_TASK_ID in $jobs" >&2; exit 2; }
echo "job ${SLURM_JOB_ID:-?} on $(hostname): trial $folder" >&2
# A run folder left unfinished by another build of uabs starts over (moved aside, never
# deleted): that build may resolve the same config.json differently, and uabs refuses to
# resume an experiment whose resolved configuration changed.
fingerprint="$(sha256sum -- "$bin" | cut -d' ' -f1)"
if [ -d "$folder/run" ] && [ ! -f "$folder/run/summary.json" ] &&
   [ "$(cat -- "$folder/run.bin" 2>/dev/null || true)" != "$fingerprint" ]; then
  stale="$folder/run.stale-$(date +%s)"
  mv -- "$folder/run" "$stale"
  echo "tune_job.sh: $folder/run was left by another build: moved to $stale" >&2
fi
printf '%s\n' "$fingerprint" >"$folder/run.bin"
start="$(date +%s.%N)"
printf '{"start": %s}\n' "$start" >"$folder/timing.json"
rc=0
"$bin" experiment "$folder/config.json" --out "$folder/run" || rc=$?
printf '{"start": %s, "end": %s, "exit": %s}\n' "$start" "$(date +%s.%N)" "$rc" >"$folder/timing.json"
exit "$rc"
