#!/usr/bin/env bash
# Runs `uabs experiment CONFIG` on a Slurm cluster: one prepare job, a job array with one
# (seed, method) pair per task (one CPU each), and one summary job (docs/cluster.md).
#
#   tools/slurm/experiment.sh CONFIG RUN [sbatch options...]
#   tools/slurm/experiment.sh urban runs/urban --partition=cpu --account=me --time=01:00:00 --mem=2G
#
# CONFIG is a preset name or a JSON file (made absolute); RUN is the run folder, which every
# node must see at the same path (a shared file system). The sbatch options are given to all
# three jobs. Prints the job ids. Running it again on the same RUN submits only the pairs
# that have no done.json yet (a failed or cancelled pair is re-run from its start), then a
# new summary job. Job logs: RUN/slurm/<job>-<id>.out.
#
# Environment:
#   UABS_BIN          the uabs binary the nodes run (default: build/uabs of this repository);
#                     it must be at the same path on every node
#   UABS_ARRAY_LIMIT  at most this many pairs running at once (the array's %M); default none
#   SBATCH            the sbatch command (default: sbatch)
#
# The pair index is the one of `uabs experiment --list-pairs` (methods-major in the order of
# experiment.methods, then experiment.seeds). Every value reaches sbatch and uabs as one
# argument; nothing is evaluated by a shell.
set -euo pipefail

usage() { sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ $# -ge 2 ] || usage
case "$1" in -h|--help) usage ;; esac

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
config="$1"
run="$2"
shift 2
UABS_BIN="${UABS_BIN:-$ROOT/build/uabs}"
SBATCH="${SBATCH:-sbatch}"

[ -x "$UABS_BIN" ] || { echo "experiment.sh: $UABS_BIN is not an executable (build it, or set UABS_BIN)" >&2; exit 2; }
UABS_BIN="$(realpath -- "$UABS_BIN")"
# A file wins over a preset of the same name, as in uabs itself.
if [ -e "$config" ]; then config="$(realpath -- "$config")"; fi
mkdir -p -- "$run/slurm"
run="$(realpath -- "$run")"
case "$run" in
  *%*) echo "experiment.sh: $run: a run folder with '%' in its path is not supported (sbatch log patterns)" >&2; exit 2 ;;
esac

# The pairs and which of them are finished, from uabs itself (cheap: nothing is prepared).
total="$("$UABS_BIN" experiment "$config" --count-pairs)"
todo=()
while IFS=$'\t' read -r index _method _seed status; do
  [ "$status" = todo ] && todo+=("$index")
done < <("$UABS_BIN" experiment "$config" --out "$run" --list-pairs)

# "0-3,5,7-9" from the sorted indices of the unfinished pairs.
ranges() {
  local out="" first="" last="" i
  for i in "$@"; do
    if [ -z "$first" ]; then first=$i; last=$i
    elif [ "$i" -eq $((last + 1)) ]; then last=$i
    else out+="${out:+,}$first$([ "$first" -eq "$last" ] || echo "-$last")"; first=$i; last=$i
    fi
  done
  [ -z "$first" ] || out+="${out:+,}$first$([ "$first" -eq "$last" ] || echo "-$last")"
  printf '%s' "$out"
}

submit() {  # sbatch --parsable prints "id" or "id;cluster"
  local id
  id="$("$SBATCH" --parsable "$@")"
  printf '%s' "${id%%;*}"
}

job="$HERE/job.sh"
prepare=$(submit --job-name=uabs-prepare --ntasks=1 --cpus-per-task=1 --output="$run/slurm/prepare-%j.out" \
  "$@" "$job" "$UABS_BIN" prepare "$config" "$run")
echo "prepare job $prepare"

after="afterok:$prepare"
if [ ${#todo[@]} -gt 0 ]; then
  spec="$(ranges "${todo[@]}")"
  [ -z "${UABS_ARRAY_LIMIT:-}" ] || spec+="%$UABS_ARRAY_LIMIT"
  pairs=$(submit --job-name=uabs-pair --ntasks=1 --cpus-per-task=1 --array="$spec" \
    --dependency="afterok:$prepare" --kill-on-invalid-dep=yes --output="$run/slurm/pair-%A_%a.out" \
    "$@" "$job" "$UABS_BIN" pair "$config" "$run")
  echo "pairs job $pairs (array $spec: ${#todo[@]} of $total pairs)"
  after="afterany:$pairs"
else
  echo "pairs: all $total pairs are done"
fi

summary=$(submit --job-name=uabs-summary --ntasks=1 --cpus-per-task=1 --dependency="$after" \
  --kill-on-invalid-dep=yes --output="$run/slurm/summary-%j.out" \
  "$@" "$job" "$UABS_BIN" summarize "$config" "$run")
echo "summary job $summary"
echo "progress: squeue -j $prepare,${pairs:+$pairs,}$summary   results: $run/summary.md"
