# `uabs live` end to end (docs/live.md): real SUMO (libsumo, and `sumo` servers over TraCI
# with a Python traci client beside uabs), on the bundled scenario and on Bologna joined
# (exit 77, skipped, when ../shared/scenarios/bologna is absent).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(live_tests_dir ${CMAKE_CURRENT_SOURCE_DIR})
foreach(scenario default bologna)
  string(SUBSTRING ${scenario} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${scenario} 1 -1 rest)
  set(tag "${first}${rest}")
  add_test(NAME Live.Windows.${tag} COMMAND Python3::Interpreter ${live_tests_dir}/test_live_windows.py $<TARGET_FILE:uabs> ${scenario})
  add_test(NAME Live.Connect.${tag} COMMAND Python3::Interpreter ${live_tests_dir}/test_live_connect.py $<TARGET_FILE:uabs> ${scenario})
  add_test(NAME Live.Resume.${tag} COMMAND Python3::Interpreter ${live_tests_dir}/test_live_resume.py $<TARGET_FILE:uabs> ${scenario})
  add_test(NAME Live.Lag.${tag} COMMAND Python3::Interpreter ${live_tests_dir}/test_live_lag.py $<TARGET_FILE:uabs> ${scenario})
  add_test(NAME Live.Fleet.${tag} COMMAND Python3::Interpreter ${live_tests_dir}/test_live_fleet.py $<TARGET_FILE:uabs> ${scenario})
  list(APPEND live_e2e Live.Windows.${tag} Live.Connect.${tag} Live.Resume.${tag} Live.Lag.${tag} Live.Fleet.${tag})
endforeach()
add_test(NAME Live.Gui COMMAND Python3::Interpreter ${live_tests_dir}/test_live_gui.py $<TARGET_FILE:uabs>)
add_test(NAME Live.Faults COMMAND Python3::Interpreter ${live_tests_dir}/test_live_faults.py $<TARGET_FILE:uabs>)
# Faults of peers and of SUMO (docs/live.md, "Faults and restarts"): hostile TraCI answers
# (a fuzz of >= 200), closed / silent / late servers, t = 0, the lock, a server shared with
# other clients, a net SUMO aborts on.
add_test(NAME Live.PeerFuzz COMMAND Python3::Interpreter ${live_tests_dir}/test_live_peer_fuzz.py $<TARGET_FILE:uabs>)
add_test(NAME Live.ConnectFaults COMMAND Python3::Interpreter ${live_tests_dir}/test_live_connect_faults.py $<TARGET_FILE:uabs>)
add_test(NAME Live.SharedServer COMMAND Python3::Interpreter ${live_tests_dir}/test_live_shared_server.py $<TARGET_FILE:uabs>)
add_test(NAME Live.SumoAbort COMMAND Python3::Interpreter ${live_tests_dir}/test_live_abort.py $<TARGET_FILE:uabs>)
add_test(NAME Live.ResumePending COMMAND Python3::Interpreter ${live_tests_dir}/test_live_resume_pending.py $<TARGET_FILE:uabs>)
add_test(NAME Live.Restart COMMAND Python3::Interpreter ${live_tests_dir}/test_live_restart.py $<TARGET_FILE:uabs>)
list(APPEND live_e2e Live.Gui Live.Faults Live.PeerFuzz Live.ConnectFaults Live.SharedServer Live.SumoAbort
  Live.ResumePending Live.Restart)
set_tests_properties(${live_e2e} PROPERTIES LABELS sumo TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  ENVIRONMENT "SUMO_HOME=/usr/share/sumo")
set_tests_properties(Live.PeerFuzz PROPERTIES TIMEOUT 1500)

# Unit tests of the live loop's internals.
uabs_add_test(test_window_stats SOURCES test_window_stats.cpp LIBS uabs_core)
target_include_directories(test_window_stats PRIVATE ${PROJECT_SOURCE_DIR}/src/live)

# The live loop on scripted traffic (no SUMO): window cuts, resume, lag.
uabs_add_test(test_live_loop SOURCES test_window_cut.cpp test_live_loop.cpp test_live_resume.cpp test_live_fleet.cpp LIBS uabs_live)
target_include_directories(test_live_loop PRIVATE ${PROJECT_SOURCE_DIR}/src/live)

# The TraCI relay's framing checks (src/traffic/sumo/traci_frames.hpp), no SUMO running.
uabs_add_test(test_traci_frames SOURCES test_traci_frames.cpp LIBS uabs_sumo)
target_include_directories(test_traci_frames PRIVATE ${PROJECT_SOURCE_DIR}/src/traffic/sumo)
