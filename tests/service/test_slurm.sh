#!/usr/bin/env bash
# ctest slurm_job_array: a real single-node Slurm cluster (tools/slurm/local_cluster.sh)
# runs the toy preset, 2 seeds x 3 methods, 6 tasks x 10 episodes, through
# tools/slurm/experiment.sh (prepare job, job array, summary job); the merged summary.json
# and every pair's logs must equal those of a single-machine `uabs experiment` of the same
# configuration, number for number (wall times aside). Then a finished pair is skipped and
# a pair whose done.json is gone is the only one re-submitted. The run folder has a space in
# its path and the configuration's name shell syntax: nothing may reach a shell unquoted.
#   bash tests/service/test_slurm.sh BUILD/uabs
# Exit 77 (ctest: skipped) when not root or slurm-wlm / munge are missing.
set -euo pipefail
UABS="$(realpath "${1:?usage: test_slurm.sh UABS_BINARY}")"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
LIMIT_S="${UABS_SLURM_TEST_LIMIT_S:-150}"

# shellcheck source=../../tools/slurm/local_cluster.sh
source "$ROOT/tools/slurm/local_cluster.sh"
if ! why="$(local_cluster_usable)"; then
  echo "SKIP: $why"
  exit 77
fi

work="$(mktemp -d /tmp/uabs-slurm-test.XXXXXX)"
ok=0
finish() {
  local_cluster_stop
  if [ "$ok" = 1 ]; then rm -rf "$work"; else echo "test_slurm: kept $work for inspection" >&2; fi
}
trap finish EXIT
trap 'exit 1' INT TERM HUP  # the EXIT trap stops the daemons
fail() {
  echo "FAIL: $*" >&2
  for f in "$work"/slurm\ run/slurm/*.out "$work"/cluster/slurmctld.log; do
    [ -f "$f" ] && { echo "--- $f" >&2; tail -15 "$f" >&2; }
  done
  exit 1
}

cat >"$work/toy.json" <<'JSON'
{"preset": "toy", "name": "toy; $(false) `false` 'q' \"dq\"",
 "experiment": {"seeds": [0, 1], "methods": ["conventional", "transfer", "comps"], "tasks": 6, "episodes": 10}}
JSON

t0=$SECONDS
"$UABS" experiment "$work/toy.json" --out "$work/local_run" >"$work/local.out" 2>&1 || { cat "$work/local.out" >&2; fail "local run"; }
echo "single machine: $((SECONDS - t0)) s"
[ "$("$UABS" experiment "$work/toy.json" --count-pairs)" = 6 ] || fail "--count-pairs is not 6"

t0=$SECONDS
local_cluster_start "$work/cluster" || fail "could not start the local cluster"
echo "cluster up in $((SECONDS - t0)) s (slurm.conf $SLURM_CONF)"

wait_job() { local_cluster_job_end "$1" "$LIMIT_S"; }  # "COMPLETED 0:0", or TIMEOUT-OF-TEST

submit() {  # experiment.sh, printing its output; sets summary_job
  UABS_BIN="$UABS" bash "$ROOT/tools/slurm/experiment.sh" "$work/toy.json" "$work/slurm run" --time=10 >"$work/submit.out" 2>&1 \
    || { cat "$work/submit.out" >&2; fail "experiment.sh"; }
  cat "$work/submit.out"
  summary_job="$(awk '$1 == "summary" && $2 == "job" {print $3}' "$work/submit.out")"
  [ -n "$summary_job" ] || fail "experiment.sh printed no summary job id"
}

t0=$SECONDS
submit
grep -q '^pairs job [0-9]* (array 0-5: 6 of 6 pairs)' "$work/submit.out" || fail "expected an array over pairs 0-5"
result="$(wait_job "$summary_job")"
echo "through Slurm: $((SECONDS - t0)) s, summary job $result"
[ "$result" = "COMPLETED 0:0" ] || fail "summary job: $result"
squeue -h -o '%i %T' | grep . && fail "jobs left in the queue"
/usr/bin/python3 "$ROOT/tools/slurm/compare_runs.py" "$work/local_run" "$work/slurm run" || fail "Slurm run differs from the single-machine run"
grep -q missing_pairs "$work/slurm run/summary.json" && fail "a complete run's summary.json names missing pairs"

# Every pair finished: a second submission runs no pair.
submit
grep -q '^pairs: all 6 pairs are done' "$work/submit.out" || fail "finished pairs were submitted again"
result="$(wait_job "$summary_job")"
[ "$result" = "COMPLETED 0:0" ] || fail "second summary job: $result"

# A pair without done.json (as after a failure) is the only one re-submitted, and re-run.
rm "$work/slurm run/comps/seed_0/done.json"
t0=$SECONDS
submit
grep -q '^pairs job [0-9]* (array 4: 1 of 6 pairs)' "$work/submit.out" || fail "expected only pair 4 (comps seed 0)"
result="$(wait_job "$summary_job")"
echo "re-run of one pair: $((SECONDS - t0)) s"
[ "$result" = "COMPLETED 0:0" ] || fail "third summary job: $result"
/usr/bin/python3 "$ROOT/tools/slurm/compare_runs.py" "$work/local_run" "$work/slurm run" || fail "re-run pair differs"
ok=1
echo "PASS"
