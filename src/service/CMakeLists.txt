add_library(uabs_service STATIC state_lock.cpp journal.cpp checkpoint.cpp spool.cpp spool_guard.cpp crash_guard.cpp
  service_settings.cpp serve.cpp serve_learner.cpp inspect.cpp inspect_fleet.cpp)
target_link_libraries(uabs_service PUBLIC uabs_runner Threads::Threads PRIVATE uabs_warnings spdlog::spdlog)
