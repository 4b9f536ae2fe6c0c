# uabs_traffic: the traffic interface and everything SUMO-free (scripted traffic, traces,
# synthetic demand, penetration selection, SUMO configuration structs).
add_library(uabs_traffic STATIC
  scripted_traffic.cpp
  trace.cpp
  penetration.cpp
  synthetic_demand.cpp
  sumo_config.cpp)
target_link_libraries(uabs_traffic PUBLIC uabs_core PRIVATE uabs_warnings)

# uabs_sumo: live SUMO behind the traffic interface. One implementation of the SUMO calls
# (sumo/api_impl.inc) compiled against libsumo (embedded) and against libtraci (TraCI);
# each translation unit includes only one of the two SUMO headers.
add_library(uabs_sumo STATIC
  sumo/api_libsumo.cpp
  sumo/api_libtraci.cpp
  sumo/net_version.cpp
  sumo/process.cpp
  sumo/scenario.cpp
  sumo/sumo_traffic.cpp)
find_package(ZLIB REQUIRED)
target_link_libraries(uabs_sumo
  PUBLIC uabs_traffic uabs_radio
  PRIVATE SUMO::libsumocpp SUMO::libtracicpp Threads::Threads ZLIB::ZLIB uabs_warnings)
