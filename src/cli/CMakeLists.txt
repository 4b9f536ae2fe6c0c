add_executable(uabs main.cpp experiment_command.cpp experiment_phases.cpp info_commands.cpp serve_command.cpp inspect_command.cpp
  live_command.cpp experiment_ranks.cpp)
target_link_libraries(uabs PRIVATE uabs_experiment uabs_service uabs_live uabs_dist CLI11::CLI11 spdlog::spdlog uabs_warnings)
set_target_properties(uabs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
