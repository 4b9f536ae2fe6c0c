# A task kind is one kind_<name>.cpp plus one line in kinds.def: the sources are globbed.
file(GLOB UABS_TASKS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(uabs_tasks STATIC ${UABS_TASKS_SOURCES})
target_link_libraries(uabs_tasks PUBLIC uabs_env uabs_sumo PRIVATE uabs_warnings)
