#!/usr/bin/env bash
# A batch script for K MPI ranks (docs/cluster.md "MPI"): runs PROGRAM on every task of the
# job, as one MPI_COMM_WORLD.
#
#   sbatch --ntasks=K [--nodes=N] [--cpus-per-task=C] --time=... tools/slurm/mpi_job.sh PROGRAM ARGS...
#   sbatch --ntasks=4 --nodes=2 tools/slurm/mpi_job.sh build/uabs experiment urban --out /shared/runs/urban
#
# UABS_MPI_LAUNCHER chooses how the ranks start: srun (default: Slurm starts them and wires
# them up over PMIx, `srun --mpi=pmix`; UABS_SRUN_MPI names another plugin, see
# `srun --mpi=list`) or mpirun (OpenMPI's launcher inside the allocation: it reads the
# job's nodes and task counts from Slurm). Both were tested on the local cluster of
# tools/slurm/local_cluster.sh (ctest dist_slurm_mpi).
set -euo pipefail
[ $# -ge 1 ] || { echo "mpi_job.sh: expected PROGRAM [ARGS...]" >&2; exit 2; }
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"  # Debian's; a job started with --export=NONE has none
launcher="${UABS_MPI_LAUNCHER:-srun}"
echo "job ${SLURM_JOB_ID:-?} on $(hostname): ${SLURM_NTASKS:-?} ranks over ${SLURM_JOB_NUM_NODES:-?} node(s) by $launcher: $*" >&2
case "$launcher" in
  srun) exec srun --mpi="${UABS_SRUN_MPI:-pmix}" "$@" ;;
  mpirun)
    root=()
    [ "$(id -u)" -ne 0 ] || root=(--allow-run-as-root)
    exec mpirun "${root[@]}" "$@" ;;
  *) echo "mpi_job.sh: UABS_MPI_LAUNCHER=$launcher: expected srun or mpirun" >&2; exit 2 ;;
esac
