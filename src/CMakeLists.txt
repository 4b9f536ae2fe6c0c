# One static library per layer; dependencies point one way (docs/architecture.md):
#   core -> traffic (positions: scripted, traces; sumo: SUMO embedded or over TraCI)
#   core -> dist (ranks exchanging parameter vectors: serial or MPI; used from runner up)
#   core -> radio;  traffic + radio -> env -> policy -> learn
#   env + sumo -> tasks;  tasks + learn -> runner -> experiment, service -> live -> cli (`uabs`)
# tools/check_layers.py checks the include graph against this order.
foreach(layer core dist traffic radio env tasks policy learn runner experiment service live cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# Everything, for tests and benchmarks that span layers.
add_library(uabs_all INTERFACE)
foreach(layer core dist traffic sumo radio env tasks policy learn runner experiment service live)
  if(TARGET uabs_${layer})
    target_link_libraries(uabs_all INTERFACE uabs_${layer})
  endif()
endforeach()
