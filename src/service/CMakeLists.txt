add_library(uabs_service STATIC experiment_config.cpp presets.cpp run_logs.cpp experiment.cpp summary.cpp
  method_factory.cpp state_lock.cpp journal.cpp checkpoint.cpp spool.cpp task_files.cpp serve.cpp inspect.cpp)
target_link_libraries(uabs_service PUBLIC uabs_learn Threads::Threads PRIVATE uabs_warnings spdlog::spdlog)
# The service's SUMO task kinds (sumo JSON, .sumocfg, OSM), live view and scenario
# generator come with the SUMO traffic layer; without it the service has toy and scripted.
if(TARGET uabs_sumo)
  target_sources(uabs_service PRIVATE task_files_sumo.cpp)
  target_link_libraries(uabs_service PUBLIC uabs_sumo)
else()
  target_sources(uabs_service PRIVATE task_files_nosumo.cpp)
endif()
