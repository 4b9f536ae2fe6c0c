# uabs_traffic: the traffic interface and everything SUMO-free (scripted traffic, traces,
# synthetic demand, penetration selection, SUMO configuration structs).
add_library(uabs_traffic STATIC
  scripted_traffic.cpp
  scripted_live_traffic.cpp
  trace.cpp
  window_recorder.cpp
  penetration.cpp
  synthetic_demand.cpp
  corridors.cpp
  sumo_config.cpp)
target_link_libraries(uabs_traffic PUBLIC uabs_core PRIVATE uabs_warnings)

# uabs_sumo: live SUMO behind the traffic interface. One implementation of the SUMO calls
# (sumo/api_impl.inc) compiled against libsumo (embedded) and against libtraci (TraCI);
# each translation unit includes only one of the two SUMO headers. Every other file is
# SUMO-free.
add_library(uabs_sumo STATIC
  sumo/api_libsumo.cpp         # the SUMO calls, embedded (+ sumo/stderr_capture.cpp)
  sumo/api_libtraci.cpp        # the SUMO calls over TraCI, and the TraCI-only ones
  sumo/stderr_capture.cpp      # libsumo's stderr while it starts or loads
  sumo/traci_connection.cpp    # TraCI: server launch, ports, sockets, watchdog
  sumo/traci_relay.cpp         # TraCI connect: the relay that checks every answer
  sumo/traci_frames.cpp        # its framing checks
  sumo/process.cpp             # server processes, executables, ports
  sumo/xml_scan.cpp            # the XML scanner for scenario files
  sumo/scenario.cpp            # .sumocfg reading and SUMO arguments
  sumo/sumo_source.cpp         # SumoTraffic: the live source
  sumo/gui_view.cpp            # its sumo-gui live view
  sumo/osm.cpp                 # OpenStreetMap conversion (netconvert)
  sumo/factory.cpp             # factories (live, record/replay) and trace keys
  sumo/task_stream.cpp         # the task streams over a scenario
  sumo/net_version.cpp)        # the version a net was written by
find_package(ZLIB REQUIRED)
target_link_libraries(uabs_sumo
  PUBLIC uabs_traffic
  PRIVATE SUMO::libsumocpp SUMO::libtracicpp Threads::Threads ZLIB::ZLIB uabs_warnings)
