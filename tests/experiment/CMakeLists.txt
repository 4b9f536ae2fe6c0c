uabs_add_test(test_heldout SOURCES test_heldout.cpp LIBS uabs_experiment LABELS unit)
# tools/tune.py on a real single-node Slurm cluster: a study runs, is interrupted, resumes,
# and records every trial's configuration and score (skipped unless root with slurm-wlm
# and munge installed: exit 77). One local cluster at a time (RESOURCE_LOCK).
add_test(NAME tune_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_tune.sh $<TARGET_FILE:uabs>)
set_tests_properties(tune_slurm PROPERTIES LABELS slurm TIMEOUT 300 SKIP_RETURN_CODE 77 RESOURCE_LOCK local_slurm
  ENVIRONMENT "SUMO_HOME=/usr/share/sumo")
