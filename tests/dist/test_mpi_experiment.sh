#!/usr/bin/env bash
# ctest dist_mpi_experiment: `mpirun -np 2 uabs experiment toy -K 2 -N 3 --seeds 2` (12
# pairs, 6 per rank) must give a run folder equal to a single-process run of the same
# experiment (tools/compare_summaries.py: summary.json, summary.md, every pair's tasks.jsonl,
# times aside), with invocations.jsonl showing one prepare, shards 0/2 and 1/2 and one
# summary; and without --out the ranks refuse to start (they would pick two folders).
#   bash tests/dist/test_mpi_experiment.sh UABS MPIRUN ON|OFF     (exit 77: skipped)
set -euo pipefail
UABS="$(realpath "${1:?usage: test_mpi_experiment.sh UABS MPIRUN ON|OFF}")"
MPIRUN="${2:?}"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if [ "${3:?}" != ON ]; then echo "SKIP: this build has no MPI (-DUABS_MPI=OFF)"; exit 77; fi
if [ "$MPIRUN" = none ] || [ ! -x "$MPIRUN" ]; then
  echo "SKIP: mpirun not found (bash tools/install-deps.sh installs openmpi-bin)"; exit 77
fi
MPI=("$MPIRUN" --oversubscribe -np 2)
[ "$(id -u)" -ne 0 ] || MPI+=(--allow-run-as-root)

work="$(mktemp -d /tmp/uabs-mpi-experiment.XXXXXX)"
ok=0
trap '[ "$ok" = 1 ] && rm -rf "$work" || echo "kept $work for inspection" >&2' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
ARGS=(experiment toy -K 2 -N 3 --seeds 2)

t0=$EPOCHREALTIME
"$UABS" "${ARGS[@]}" --out "$work/single" >"$work/single.out" 2>&1 || { cat "$work/single.out" >&2; fail "single run"; }
t1=$EPOCHREALTIME
"${MPI[@]}" "$UABS" "${ARGS[@]}" --out "$work/mpi" >"$work/mpi.out" 2>&1 || { cat "$work/mpi.out" >&2; fail "mpirun -np 2"; }
t2=$EPOCHREALTIME
awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN { printf "one process %.1f s, mpirun -np 2 %.1f s (wall, this machine)\n", b - a, c - b }'

[ "$(grep -cx "$work/mpi" "$work/mpi.out")" = 1 ] || fail "rank 0 alone should print the run folder once"
/usr/bin/python3 "$ROOT/tools/compare_summaries.py" "$work/single" "$work/mpi" || fail "the mpirun run differs from one process"
/usr/bin/python3 - "$work/mpi/invocations.jsonl" <<'PY' || fail "invocations.jsonl"
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
seen = sorted((l.get("phase"), l.get("shard"), l.get("pairs_run")) for l in lines)
want = sorted([("prepare", None, 0), ("pairs", "0/2", 6), ("pairs", "1/2", 6), ("summarize", None, 0)])
if seen != want:
    sys.exit("invocations: %r, expected %r" % (seen, want))
PY

if "${MPI[@]}" "$UABS" "${ARGS[@]}" >"$work/noout.out" 2>&1; then fail "mpirun without --out was accepted"; fi
grep -q "the ranks share one run folder: give --out RUN" "$work/noout.out" || { cat "$work/noout.out" >&2; fail "no clear error without --out"; }
ok=1
echo PASS
