add_library(uabs_policy STATIC mlp.cpp)
target_link_libraries(uabs_policy PUBLIC uabs_core PRIVATE uabs_warnings)
