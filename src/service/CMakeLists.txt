add_library(uabs_service STATIC experiment_config.cpp presets.cpp run_logs.cpp experiment.cpp summary.cpp
  method_factory.cpp state_lock.cpp journal.cpp checkpoint.cpp spool.cpp task_files.cpp task_files_nosumo.cpp
  serve.cpp inspect.cpp run_program.cpp)
target_link_libraries(uabs_service PUBLIC uabs_learn Threads::Threads PRIVATE uabs_warnings spdlog::spdlog)
