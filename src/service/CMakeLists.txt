add_library(uabs_service STATIC experiment_config.cpp presets.cpp run_logs.cpp experiment.cpp experiment_pairs.cpp summary.cpp
  method_factory.cpp state_lock.cpp journal.cpp checkpoint.cpp spool.cpp task_files.cpp task_files_sumo.cpp
  serve.cpp inspect.cpp)
target_link_libraries(uabs_service PUBLIC uabs_learn uabs_sumo Threads::Threads PRIVATE uabs_warnings spdlog::spdlog)
set_source_files_properties(experiment_config.cpp PROPERTIES COMPILE_DEFINITIONS "UABS_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
