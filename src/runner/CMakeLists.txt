add_library(uabs_runner STATIC experiment_config.cpp presets.cpp setup.cpp run_logs.cpp live_view_observer.cpp
  task_runner.cpp fleet_task_runner.cpp pacer.cpp)
target_link_libraries(uabs_runner PUBLIC uabs_tasks uabs_learn PRIVATE uabs_warnings)
set_source_files_properties(experiment_config.cpp PROPERTIES COMPILE_DEFINITIONS "UABS_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
