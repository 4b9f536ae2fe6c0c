# The dist layer: unit tests (no MPI needed), the reduction probe under a real mpirun and in
# serial mode, `uabs experiment` under mpirun against one process, and the probe through the
# local Slurm cluster. The MPI tests skip (exit 77) without mpirun or in a -DUABS_MPI=OFF build.
uabs_add_test(test_dist SOURCES test_dist.cpp LIBS uabs_dist LABELS unit)

add_executable(mpi_reduce_probe mpi_reduce_probe.cpp)
target_link_libraries(mpi_reduce_probe PRIVATE uabs_dist uabs_warnings)

find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(_mpirun "${UABS_MPIEXEC}")
if(NOT _mpirun)
  set(_mpirun "none")
endif()
set(_mpi_flag OFF)
if(UABS_MPI)
  set(_mpi_flag ON)
endif()
add_test(NAME dist_mpi_probe
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_probe.py $<TARGET_FILE:mpi_reduce_probe> ${_mpirun} ${_mpi_flag})
add_test(NAME dist_mpi_experiment
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_experiment.sh $<TARGET_FILE:uabs> ${_mpirun} ${_mpi_flag})
add_test(NAME dist_slurm_mpi
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm_mpi.sh $<TARGET_FILE:mpi_reduce_probe> ${_mpirun} ${_mpi_flag})
set_tests_properties(dist_mpi_probe PROPERTIES LABELS mpi TIMEOUT 180 SKIP_RETURN_CODE 77)
set_tests_properties(dist_mpi_experiment PROPERTIES LABELS mpi TIMEOUT 600 SKIP_RETURN_CODE 77
  ENVIRONMENT "SUMO_HOME=/usr/share/sumo")
set_tests_properties(dist_slurm_mpi PROPERTIES LABELS "mpi;slurm" TIMEOUT 300 SKIP_RETURN_CODE 77 RESOURCE_LOCK local_slurm)

# `uabs live` over 2 ranks (docs/cluster.md, "uabs live over ranks"): under mpirun and in
# serial mode (--ranks 2), the same theta^0 hash on both ranks at every window and equal
# numbers; a rank that leaves; and the same as a 2-task sbatch job on the local cluster.
add_test(NAME Dist.MpiLive
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_live.py $<TARGET_FILE:uabs> ${_mpirun} ${_mpi_flag})
# The same with a fleet of 2 UABS per rank: every kept initialisation shared (issue 22's U per rank).
add_test(NAME Dist.MpiLiveFleet
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_live_fleet.py $<TARGET_FILE:uabs> ${_mpirun} ${_mpi_flag})
set_tests_properties(Dist.MpiLiveFleet PROPERTIES LABELS "mpi;sumo" TIMEOUT 900 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  ENVIRONMENT "SUMO_HOME=/usr/share/sumo")
add_test(NAME Dist.SlurmLive
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm_live.sh $<TARGET_FILE:uabs> ${_mpirun} ${_mpi_flag})
set_tests_properties(Dist.MpiLive PROPERTIES LABELS "mpi;sumo" TIMEOUT 1200 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  ENVIRONMENT "SUMO_HOME=/usr/share/sumo")
set_tests_properties(Dist.SlurmLive PROPERTIES LABELS "mpi;slurm;sumo" TIMEOUT 1200 SKIP_RETURN_CODE 77
  RESOURCE_LOCK local_slurm ENVIRONMENT "SUMO_HOME=/usr/share/sumo")
