uabs_add_test(test_service_units SOURCES test_journal.cpp test_checkpoint.cpp test_spool.cpp test_inspect.cpp test_docker.cpp
  LIBS uabs_service LABELS unit)
uabs_add_test(test_serve SOURCES test_serve.cpp LIBS uabs_service LABELS service)
add_dependencies(test_serve uabs)
uabs_add_test(test_serve_fleet SOURCES test_serve_fleet.cpp LIBS uabs_service LABELS service)
uabs_add_test(test_bad_inputs SOURCES test_bad_inputs.cpp LIBS uabs_service LABELS service)
add_dependencies(test_bad_inputs uabs)
if(TARGET uabs_sumo)
  uabs_add_test(test_serve_sumo SOURCES test_serve_sumo.cpp LIBS uabs_service LABELS sumo)
  add_dependencies(test_serve_sumo uabs)
endif()
# A real single-node Slurm cluster runs an experiment as a job array (skipped unless root
# with slurm-wlm and munge installed: exit 77).
add_test(NAME slurm_job_array COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm.sh $<TARGET_FILE:uabs>)
set_tests_properties(slurm_job_array PROPERTIES LABELS slurm TIMEOUT 300 SKIP_RETURN_CODE 77 RESOURCE_LOCK local_slurm
  ENVIRONMENT "SUMO_HOME=/usr/share/sumo")
