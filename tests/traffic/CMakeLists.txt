# Traffic tests. `unit`: SUMO-free. `sumo`: drive real SUMO (embedded libsumo, and real
# sumo / sumo-gui servers over TraCI); tests on Bologna skip when ../shared is absent.
uabs_add_test(test_scripted_traffic SOURCES test_scripted_traffic.cpp LIBS uabs_traffic)
uabs_add_test(test_trace SOURCES test_trace.cpp LIBS uabs_traffic)
uabs_add_test(test_synthetic_demand SOURCES test_synthetic_demand.cpp LIBS uabs_traffic)
uabs_add_test(test_sumo_scenario SOURCES test_sumo_scenario.cpp LIBS uabs_sumo)
target_include_directories(test_sumo_scenario PRIVATE ${PROJECT_SOURCE_DIR}/src/traffic/sumo)

uabs_add_test(test_sumo_default SOURCES test_sumo_default.cpp LIBS uabs_sumo GTest::gmock LABELS sumo)
target_include_directories(test_sumo_default PRIVATE ${PROJECT_SOURCE_DIR}/src/traffic/sumo)
uabs_add_test(test_sumo_faults SOURCES test_sumo_faults.cpp LIBS uabs_sumo GTest::gmock LABELS sumo)
target_include_directories(test_sumo_faults PRIVATE ${PROJECT_SOURCE_DIR}/src/traffic/sumo)
uabs_add_test(test_sumo_bologna SOURCES test_sumo_bologna.cpp LIBS uabs_sumo uabs_radio GTest::gmock LABELS sumo)
uabs_add_test(test_sumo_gui SOURCES test_sumo_gui.cpp LIBS uabs_sumo uabs_radio GTest::gmock LABELS sumo)
target_include_directories(test_sumo_gui PRIVATE ${PROJECT_SOURCE_DIR}/src/traffic/sumo)
uabs_add_test(test_sumo_osm SOURCES test_sumo_osm.cpp LIBS uabs_sumo GTest::gmock LABELS sumo)
uabs_add_test(test_window_recorder SOURCES test_window_recorder.cpp LIBS uabs_sumo LABELS sumo)
