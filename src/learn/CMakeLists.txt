# A method is one source file plus one line in methods.def: the sources are globbed.
file(GLOB UABS_LEARN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(uabs_learn STATIC ${UABS_LEARN_SOURCES})
target_link_libraries(uabs_learn PUBLIC uabs_policy uabs_env PRIVATE uabs_warnings)
