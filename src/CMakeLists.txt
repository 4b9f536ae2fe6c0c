# One static library per layer; dependencies point one way:
# core -> traffic -> radio -> env -> policy -> learn -> service -> cli (the `uabs` binary).
foreach(layer core traffic radio env policy learn service cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# Everything, for tests and benchmarks that span layers.
add_library(uabs_all INTERFACE)
foreach(layer core traffic sumo radio env policy learn service)
  if(TARGET uabs_${layer})
    target_link_libraries(uabs_all INTERFACE uabs_${layer})
  endif()
endforeach()
