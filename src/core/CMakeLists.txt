add_library(uabs_core STATIC binary_io.cpp build_info.cpp config_fields.cpp files.cpp progress.cpp)
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty --tags
                OUTPUT_VARIABLE UABS_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT UABS_GIT_DESCRIBE)
  set(UABS_GIT_DESCRIBE "unknown")
endif()
set_source_files_properties(build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "UABS_VERSION=\"${PROJECT_VERSION}\";UABS_GIT=\"${UABS_GIT_DESCRIBE}\";UABS_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";UABS_ARCH_FLAGS=\"${UABS_ARCH_FLAGS}\"")
target_include_directories(uabs_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(uabs_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog PRIVATE uabs_warnings)
