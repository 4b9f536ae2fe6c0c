# Micro-benchmarks (Google Benchmark). Whole-episode comparisons against SUMO and Python
# live in bench/*.sh and print ratios measured in one run.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE uabs_all benchmark::benchmark CLI11::CLI11 uabs_warnings)
endforeach()
