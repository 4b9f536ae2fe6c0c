add_library(uabs_core STATIC binary_io.cpp build_info.cpp config_fields.cpp files.cpp progress.cpp utf8.cpp)
add_custom_target(uabs_git_describe
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/git_describe.hpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_describe.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/git_describe.hpp
  COMMENT "uabs: recording git describe")
add_dependencies(uabs_core uabs_git_describe)
target_include_directories(uabs_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
set_source_files_properties(build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "UABS_VERSION=\"${PROJECT_VERSION}\";UABS_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";UABS_ARCH_FLAGS=\"${UABS_ARCH_FLAGS}\"")
target_include_directories(uabs_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(uabs_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog PRIVATE uabs_warnings)
