add_library(uabs_service STATIC experiment_config.cpp presets.cpp run_logs.cpp experiment.cpp summary.cpp)
target_link_libraries(uabs_service PUBLIC uabs_learn Threads::Threads PRIVATE uabs_warnings)
set_source_files_properties(experiment_config.cpp PROPERTIES COMPILE_DEFINITIONS "UABS_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
