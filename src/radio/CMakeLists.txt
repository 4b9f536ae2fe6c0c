add_library(uabs_radio STATIC channel.cpp packets.cpp)
target_link_libraries(uabs_radio PUBLIC uabs_core PRIVATE uabs_warnings)
