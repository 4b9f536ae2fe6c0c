#!/usr/bin/env bash
# ctest tune_slurm: tools/tune.py runs a search space to completion on a real single-node
# Slurm cluster (tools/slurm/local_cluster.sh): toy, two learners x 2 trials, 3 tasks x 3
# episodes on seed 100. First only one trial is submitted and its job is cancelled while it
# runs (an interrupted job); a second submission runs exactly the three unfinished trials,
# and the interrupted one resumes. Then every trial's configuration and score is recorded
# (trials.jsonl), a trial's run equals a single-machine `uabs experiment` of its
# config.json number for number, the score is re-computed here from tasks.jsonl, and a
# changed space is refused for the same study folder.
#   bash tests/experiment/test_tune.sh BUILD/uabs
# Exit 77 (ctest: skipped) when not root or slurm-wlm / munge are missing.
set -euo pipefail
UABS="$(realpath "${1:?usage: test_tune.sh UABS_BINARY}")"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
LIMIT_S="${UABS_SLURM_TEST_LIMIT_S:-150}"
TUNE=(/usr/bin/python3 "$ROOT/tools/tune.py")

# shellcheck source=../../tools/slurm/local_cluster.sh
source "$ROOT/tools/slurm/local_cluster.sh"
if ! why="$(local_cluster_usable)"; then
  echo "SKIP: $why"
  exit 77
fi

work="$(mktemp -d /tmp/uabs-tune-test.XXXXXX)"
ok=0
finish() {
  local_cluster_stop
  if [ "$ok" = 1 ]; then rm -rf "$work"; else echo "test_tune: kept $work for inspection" >&2; fi
}
trap finish EXIT
trap 'exit 1' INT TERM HUP
fail() {
  echo "FAIL: $*" >&2
  for f in "$work"/study/slurm/*.out "$work"/cluster/slurmctld.log; do
    [ -f "$f" ] && { echo "--- $f" >&2; tail -15 "$f" >&2; }
  done
  exit 1
}

cat >"$work/space.json" <<'JSON'
{"base": "toy", "seed": 5, "trials": 2, "score": {"from_task": 1},
 "set": {"experiment.tasks": 3, "experiment.episodes": 3},
 "learners": {
   "transfer": {"method": "transfer",
                "space": {"reinforce.learning_rate": {"log_uniform": [1e-4, 1e-1]},
                          "reinforce.returns": {"choice": ["raw", "normalized"]}}},
   "comps": {"method": "comps", "set": {"comps.meta_iterations": 20},
             "space": {"comps.meta_learning_rate": {"log_uniform": [1e-5, 1e-2]},
                       "comps.meta_batch_tasks": {"int_uniform": [1, 3]}}}}}
JSON

local_cluster_start "$work/cluster" || fail "could not start the local cluster"

wait_job() {  # the final state of job $1 (all its array tasks)
  local id=$1 until=$((SECONDS + LIMIT_S))
  while squeue -h -j "$id" 2>/dev/null | grep -q .; do
    [ $SECONDS -lt $until ] || { echo "TIMEOUT-OF-TEST"; return 0; }
    sleep 0.5
  done
  echo done
}
submit() {  # tune.py --slurm with its arguments; prints the array job id
  "${TUNE[@]}" "$work/space.json" --study "$work/study" --seeds 100 --bin "$UABS" --slurm "$@" >"$work/submit.out" 2>&1 \
    || { cat "$work/submit.out" >&2; fail "tune.py --slurm $*"; }
  awk '$2 == "job" && $3 == "array" {print $4}' "$work/submit.out" | tr -d :
}

# 1. One trial, cancelled while it runs: an interrupted job.
job="$(submit --limit 1 -- --time=10)"
[ -n "$job" ] || fail "no job id: $(cat "$work/submit.out")"
first="$work/study/trials/transfer/0000"
until=$((SECONDS + LIMIT_S))
until [ -d "$first/run/transfer" ]; do [ $SECONDS -lt $until ] || fail "trial 0 never started"; sleep 0.1; done
scancel "$job"
[ "$(wait_job "$job")" = done ] || fail "cancelled job did not leave the queue"
if [ -f "$first/run/summary.json" ]; then  # it finished before the cancel: leave it as a killed job would
  echo "note: trial 0 finished before the cancel reached it; its pair is marked unfinished instead"
  rm -f "$first/run/summary.json" "$first/run/transfer/seed_100/done.json"
fi

# 2. The second submission runs the unfinished trials only, the interrupted one resumed.
job="$(submit -- --time=10)"
grep -q ": 4 trials" "$work/submit.out" || fail "unexpected submission: $(cat "$work/submit.out")"
[ "$(wait_job "$job")" = done ] || fail "job array did not finish"
"${TUNE[@]}" "$work/space.json" --study "$work/study" --seeds 100 --status | tee "$work/status.out"
grep -q "4 finished, 0 running, 0 waiting" "$work/status.out" || fail "not every trial finished"
job="$(submit -- --time=10)"
grep -q "every trial is finished" "$work/submit.out" || fail "finished trials were submitted again"

# 3. Every trial's configuration and score, recorded and re-computable.
"${TUNE[@]}" "$work/space.json" --study "$work/study" --seeds 100 --collect >"$work/collect.out" || fail "collect"
/usr/bin/python3 - "$work/study" <<'PY' || fail "trials.jsonl"
import json, os, sys
study = sys.argv[1]
rows = [json.loads(l) for l in open(os.path.join(study, "trials.jsonl"))]
assert len(rows) == 4 and {r["learner"] for r in rows} == {"transfer", "comps"}, rows
for r in rows:
    folder = os.path.join(study, "trials", r["learner"], "%04d" % r["trial"])
    cfg = json.load(open(os.path.join(folder, "run", "config.json")))
    vals = [json.loads(l)["mean_packets"] for m in os.listdir(os.path.join(folder, "run"))
            if os.path.isdir(os.path.join(folder, "run", m)) for l in open(os.path.join(folder, "run", m, "seed_100", "tasks.jsonl"))
            if json.loads(l)["task"] >= 1]
    assert len(vals) == 2 and abs(r["score"] - sum(vals) / 2) < 1e-12, (r, vals)
    for key, value in r["keys"].items():  # the drawn keys are what ran
        node = cfg
        for p in key.split("."):
            node = node[p]
        assert node == value, (key, node, value)
w = json.load(open(os.path.join(study, "winners.json")))
assert set(w) == {"transfer", "comps"}
for name, r in w.items():
    assert r["score"] == max(x["score"] for x in rows if x["learner"] == name)
print("trials.jsonl: 4 trials, scores re-computed, keys as run")
PY

# 4. A trial equals a single-machine run of its config.json.
"$UABS" experiment "$first/config.json" --out "$work/local" >"$work/local.out" 2>&1 || fail "local run"
/usr/bin/python3 "$ROOT/tools/compare_summaries.py" "$work/local" "$first/run" || fail "the Slurm trial differs from a local run"

# 4b. The table and the winner's --set options read trials.jsonl: one row per learner, and
#     the winner's options are its drawn keys.
"${TUNE[@]}" "$work/space.json" --study "$work/study" --table >"$work/table.md" || fail "--table"
[ "$(grep -c '^| \(transfer\|comps\) |' "$work/table.md")" = 2 ] || fail "table: $(cat "$work/table.md")"
"${TUNE[@]}" "$work/space.json" --study "$work/study" --winner-set comps >"$work/winner.txt" || fail "--winner-set"
/usr/bin/python3 - "$work/study" "$work/winner.txt" <<'PY' || fail "--winner-set is not the winner's keys"
import json, os, sys
w = json.load(open(os.path.join(sys.argv[1], "winners.json")))["comps"]["keys"]
for line in open(sys.argv[2]):
    k, v = line.rstrip("\n").split("=", 1)
    assert k in w and (v == w[k] if isinstance(w[k], str) else json.loads(v) == w[k]), (k, v, w.get(k))
PY

# 5. A changed space is refused on the same study.
sed 's/"seed": 5/"seed": 6/' "$work/space.json" >"$work/space2.json"
if "${TUNE[@]}" "$work/space2.json" --study "$work/study" --seeds 100 --status >"$work/changed.out" 2>&1; then
  fail "a changed space was accepted"
fi
grep -q "the space changed" "$work/changed.out" || fail "no reason given: $(cat "$work/changed.out")"
ok=1
echo "PASS"
