# A channel model is one source file plus one line in channel_models.def.
add_library(uabs_radio STATIC channel.cpp channel_registry.cpp packets.cpp)
target_link_libraries(uabs_radio PUBLIC uabs_core PRIVATE uabs_warnings)
