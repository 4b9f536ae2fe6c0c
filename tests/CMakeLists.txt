include(GoogleTest)

# uabs_add_test(<name> SOURCES ... LIBS ...): one GoogleTest binary, each TEST a ctest.
function(uabs_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main uabs_warnings)
  target_compile_definitions(${name} PRIVATE
    UABS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    UABS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_LIST_DIR}/..)
  set(labels ${ARG_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}"
    ENVIRONMENT "SUMO_HOME=/usr/share/sumo")
endfunction()

foreach(layer core dist traffic radio env policy learn tasks runner experiment service cli layers)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
# Python tools for `uabs live` (no C++ target; see tests/live_tools/CMakeLists.txt).
add_subdirectory(live_tools)
add_subdirectory(live)
