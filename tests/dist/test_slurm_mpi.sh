#!/usr/bin/env bash
# ctest dist_slurm_mpi: the reduction probe as one MPI job of 2 tasks on a real single-node
# Slurm cluster (tools/slurm/local_cluster.sh): `sbatch --ntasks=2 tools/slurm/mpi_job.sh
# mpi_reduce_probe`, once with the ranks started by srun (--mpi=pmix) and once by mpirun
# inside the allocation. Each job's two ranks must print the same hash at every one of the 30
# windows, equal to the serial mode's (2 virtual ranks in one process).
#   bash tests/dist/test_slurm_mpi.sh PROBE MPIRUN ON|OFF
# Exit 77 (ctest: skipped) without MPI in the build, mpirun, root, slurm-wlm or munge.
set -euo pipefail
PROBE="$(realpath "${1:?usage: test_slurm_mpi.sh PROBE MPIRUN ON|OFF}")"
MPIRUN="${2:?}"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
LIMIT_S="${UABS_SLURM_TEST_LIMIT_S:-120}"
if [ "${3:?}" != ON ]; then echo "SKIP: this build has no MPI (-DUABS_MPI=OFF)"; exit 77; fi
if [ "$MPIRUN" = none ] || [ ! -x "$MPIRUN" ]; then echo "SKIP: mpirun not found"; exit 77; fi
# shellcheck source=../../tools/slurm/local_cluster.sh
source "$ROOT/tools/slurm/local_cluster.sh"
if ! why="$(local_cluster_usable)"; then echo "SKIP: $why"; exit 77; fi

work="$(mktemp -d /tmp/uabs-slurm-mpi.XXXXXX)"
ok=0
finish() {
  local_cluster_stop
  if [ "$ok" = 1 ]; then rm -rf "$work"; else echo "test_slurm_mpi: kept $work for inspection" >&2; fi
}
trap finish EXIT
trap 'exit 1' INT TERM HUP  # the EXIT trap stops the daemons
fail() {
  echo "FAIL: $*" >&2
  for f in "$work"/*.out "$work"/cluster/slurmd.log; do [ -f "$f" ] && { echo "--- $f" >&2; tail -15 "$f" >&2; }; done
  exit 1
}

"$PROBE" --serial 2 >"$work/serial.txt" || fail "serial probe"
local_cluster_start "$work/cluster" || fail "could not start the local cluster"

wait_job() { local_cluster_job_end "$1" "$LIMIT_S"; }  # "COMPLETED 0:0", or TIMEOUT-OF-TEST

for launcher in srun mpirun; do
  job="$(UABS_MPI_LAUNCHER=$launcher sbatch --parsable --ntasks=2 --time=5 -o "$work/$launcher.out" \
           "$ROOT/tools/slurm/mpi_job.sh" "$PROBE")" || fail "sbatch ($launcher)"
  result="$(wait_job "$job")"
  [ "$result" = "COMPLETED 0:0" ] || fail "job $job ($launcher): $result"
  grep -q "2 ranks over 1 node(s) by $launcher" "$work/$launcher.out" || fail "$launcher: not 2 ranks"
  /usr/bin/python3 - "$work/$launcher.out" "$work/serial.txt" "$launcher" <<'PY' || fail "$launcher: hashes"
import re, sys
line = re.compile(r"^window (\d+) rank (\d+) hash ([0-9a-f]{16}) ")
def table(path):
    return {(int(m.group(1)), int(m.group(2))): m.group(3) for m in map(line.match, open(path)) if m}
job, serial = table(sys.argv[1]), table(sys.argv[2])
want = [(w, r) for w in range(30) for r in range(2)]
if sorted(job) != want or sorted(serial) != want:
    sys.exit("expected 30 windows x 2 ranks, got %d (job) and %d (serial) lines" % (len(job), len(serial)))
bad = [w for w in range(30) if not job[(w, 0)] == job[(w, 1)] == serial[(w, 0)]]
if bad:
    sys.exit("windows %s: job %s / %s, serial %s" % (bad, job[(bad[0], 0)], job[(bad[0], 1)], serial[(bad[0], 0)]))
print("%s: 30 windows, both ranks at the serial mode's hash (last %s)" % (sys.argv[3], job[(29, 0)]))
PY
done
ok=1
echo PASS
