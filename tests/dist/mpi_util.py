"""What the MPI tests of tests/dist share: whether this build and machine can run them, and
the launcher's command prefix."""
import os


def mpirun_prefix(mpirun, flag, ranks=2, bind_none=True):
    """`mpirun --oversubscribe [-bind-to none] -np RANKS [--allow-run-as-root]`, or None after
    printing why the test is skipped (a build without MPI, no mpirun)."""
    if flag != "ON":
        print("SKIP: this build has no MPI (-DUABS_MPI=OFF)")
        return None
    if mpirun == "none" or not os.access(mpirun, os.X_OK):
        print("SKIP: mpirun not found (bash tools/install-deps.sh installs openmpi-bin)")
        return None
    return ([mpirun, "--oversubscribe"] + (["--bind-to", "none"] if bind_none else []) + ["-np", str(ranks)] +
            (["--allow-run-as-root"] if os.getuid() == 0 else []))
