add_library(uabs_core STATIC binary_io.cpp config_fields.cpp files.cpp progress.cpp)
target_include_directories(uabs_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(uabs_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog PRIVATE uabs_warnings)
