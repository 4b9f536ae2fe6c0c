#!/usr/bin/env bash
# ctest Dist.SlurmLive: `uabs live` over 2 ranks as one 2-task sbatch job on a real
# single-node Slurm cluster (tools/slurm/local_cluster.sh): `sbatch --ntasks=2
# tools/slurm/mpi_job.sh uabs live ...` (the ranks started by srun --mpi=pmix), 3 windows
# of 60 s of the bundled scenario. Both ranks must log the same theta^0 hash at every
# window, and every number must equal the serial mode's (`uabs live --ranks 2`):
# tests/dist/test_mpi_live.py --compare.
#   bash tests/dist/test_slurm_live.sh UABS MPIRUN ON|OFF
# Exit 77 (ctest: skipped) without MPI in the build, mpirun, sumo, root, slurm-wlm or munge.
set -euo pipefail
UABS="$(realpath "${1:?usage: test_slurm_live.sh UABS MPIRUN ON|OFF}")"
MPIRUN="${2:?}"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
LIMIT_S="${UABS_SLURM_TEST_LIMIT_S:-600}"
if [ "${3:?}" != ON ]; then echo "SKIP: this build has no MPI (-DUABS_MPI=OFF)"; exit 77; fi
if [ "$MPIRUN" = none ] || [ ! -x "$MPIRUN" ]; then echo "SKIP: mpirun not found"; exit 77; fi
command -v sumo >/dev/null || { echo "SKIP: sumo not found"; exit 77; }
# shellcheck source=../../tools/slurm/local_cluster.sh
source "$ROOT/tools/slurm/local_cluster.sh"
if ! why="$(local_cluster_usable)"; then echo "SKIP: $why"; exit 77; fi

work="$(mktemp -d /tmp/uabs-slurm-live.XXXXXX)"
chmod 755 "$work"
ok=0
finish() {
  local_cluster_stop
  if [ "$ok" = 1 ]; then rm -rf "$work"; else echo "test_slurm_live: kept $work for inspection" >&2; fi
}
trap finish EXIT
trap 'exit 1' INT TERM HUP  # the EXIT trap stops the daemons
fail() {
  echo "FAIL: $*" >&2
  for f in "$work"/*.out "$work"/cluster/slurmd.log; do [ -f "$f" ] && { echo "--- $f" >&2; tail -25 "$f" >&2; }; done
  exit 1
}
CFG="$ROOT/sumo_scenarios/default/default.sumocfg"
ARGS=(live urban --seed 7 --windows 3 --set live.window_steps=60 --set live.episodes=3 --set live.min_window_steps=30
      --set live.abrupt_factor=1000000 --set live.penetration_rate=0.3 --set live.synchronous=true)

"$UABS" "${ARGS[@]}" --state "$work/serial" --ranks 2 --sumocfg "$CFG" >"$work/serial.out" 2>&1 \
  || { cat "$work/serial.out" >&2; fail "uabs live --ranks 2"; }
local_cluster_start "$work/cluster" || fail "could not start the local cluster"

job="$(sbatch --parsable --ntasks=2 --time=10 -o "$work/job.out" \
         "$ROOT/tools/slurm/mpi_job.sh" "$UABS" "${ARGS[@]}" --state "$work/job" --sumocfg "$CFG,$CFG")" || fail "sbatch"
result="$(local_cluster_job_end "$job" "$LIMIT_S")"
[ "$result" = TIMEOUT-OF-TEST ] && { scancel "$job" || true; fail "job $job not ended after $LIMIT_S s"; }
[ "$result" = "COMPLETED 0:0" ] || fail "job $job: $result"
grep -q "2 ranks over 1 node(s) by srun" "$work/job.out" || fail "not 2 ranks"
/usr/bin/python3 "$ROOT/tests/dist/test_mpi_live.py" --compare "$work/job" "$work/serial" 3 || fail "job against serial"
ok=1
echo PASS
