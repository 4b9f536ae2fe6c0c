add_library(uabs_experiment STATIC experiment.cpp experiment_pairs.cpp heldout.cpp summary.cpp)
target_link_libraries(uabs_experiment PUBLIC uabs_runner Threads::Threads PRIVATE uabs_warnings)
