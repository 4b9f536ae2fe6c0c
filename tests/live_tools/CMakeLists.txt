# The tools for `uabs live` (one continuous SUMO simulation cut into windows): the day-long
# scenario maker, a TraCI position recorder for several clients of one SUMO server, and a
# TraCI proxy that counts the commands a client sends. Python (stdlib + SUMO's traci);
# Bologna tests exit 77 (skipped) when ../shared/scenarios/bologna is absent.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(live_dir ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME LiveTools.DayScenario.Default COMMAND Python3::Interpreter ${live_dir}/test_day_scenario.py default)
add_test(NAME LiveTools.DayScenario.Bologna COMMAND Python3::Interpreter ${live_dir}/test_day_scenario.py bologna)
add_test(NAME LiveTools.TraciClients.Default COMMAND Python3::Interpreter ${live_dir}/test_traci_client.py default)
add_test(NAME LiveTools.TraciClients.Bologna COMMAND Python3::Interpreter ${live_dir}/test_traci_client.py bologna)
add_test(NAME LiveTools.TraciProxy.Default COMMAND Python3::Interpreter ${live_dir}/test_traci_proxy.py default)
add_test(NAME LiveTools.TraciProxy.Bologna COMMAND Python3::Interpreter ${live_dir}/test_traci_proxy.py bologna)
set(live_tests LiveTools.DayScenario.Default LiveTools.DayScenario.Bologna
  LiveTools.TraciClients.Default LiveTools.TraciClients.Bologna
  LiveTools.TraciProxy.Default LiveTools.TraciProxy.Bologna)
set_tests_properties(${live_tests} PROPERTIES LABELS sumo TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT "SUMO_HOME=/usr/share/sumo")
# tools/tuned_table.py (issue 19's seeds 0-9 tables across the tuned runs' folders) on synthetic
# run folders with hand-computed values: Python only, no SUMO.
add_test(NAME LiveTools.TunedTable COMMAND Python3::Interpreter ${live_dir}/test_tuned_table.py)
set_tests_properties(LiveTools.TunedTable PROPERTIES LABELS unit TIMEOUT 120)
# tools/plot_heldout.py (the held-out figures; issue 19's rows of several tuned runs) on synthetic
# run folders with hand-computed lines: Python only, no SUMO.
add_test(NAME LiveTools.PlotHeldout COMMAND Python3::Interpreter ${live_dir}/test_plot_heldout.py)
set_tests_properties(LiveTools.PlotHeldout PROPERTIES LABELS unit TIMEOUT 120)
# tools/tune/plot_trials.py (every trial of a tuning study) on a synthetic trials.jsonl: Python only.
add_test(NAME LiveTools.PlotTrials COMMAND Python3::Interpreter ${live_dir}/test_plot_trials.py)
set_tests_properties(LiveTools.PlotTrials PROPERTIES LABELS unit TIMEOUT 120)
# tools/plot_results.py on a fleet (issue 21): a two-UABS toy run of the binary, one trajectory per
# UABS in traffic.sumo.gui.fleet_rgba's colours, per-UABS packet lines; one UABS as before. No SUMO.
add_test(NAME LiveTools.FleetFigures COMMAND Python3::Interpreter ${live_dir}/test_fleet_figures.py $<TARGET_FILE:uabs>)
set_tests_properties(LiveTools.FleetFigures PROPERTIES LABELS unit TIMEOUT 120 SKIP_RETURN_CODE 77)
# tools/osm_scenario.py (issue 22's OSM city) on ../shared/scenarios/osm: sumo runs it, the same
# seed gives byte-identical files, hostile extracts are named, and uabs live flies 2 windows on it.
add_test(NAME LiveTools.OsmScenario COMMAND Python3::Interpreter ${live_dir}/test_osm_scenario.py $<TARGET_FILE:uabs>)
set_tests_properties(LiveTools.OsmScenario PROPERTIES LABELS sumo TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  ENVIRONMENT "SUMO_HOME=/usr/share/sumo")
# tools/multi_city_table.py (issue 22's shared-vs-alone table) on a synthetic study folder with
# hand-computed values: Python only, no SUMO.
add_test(NAME LiveTools.MultiCityTable COMMAND Python3::Interpreter ${live_dir}/test_multi_city_table.py)
set_tests_properties(LiveTools.MultiCityTable PROPERTIES LABELS unit TIMEOUT 120)
# tools/tuned_live_table.py (issue 19's online table with tuned settings) on a synthetic
# archive with hand-computed values: Python only, no SUMO.
add_test(NAME LiveTools.TunedLiveTable COMMAND Python3::Interpreter ${live_dir}/test_tuned_live_table.py)
set_tests_properties(LiveTools.TunedLiveTable PROPERTIES LABELS unit TIMEOUT 120)
# tools/fleet_live_table.py (issue 21's fleet study table) on a synthetic archive with
# hand-computed values: Python only, no SUMO.
add_test(NAME LiveTools.FleetLiveTable COMMAND Python3::Interpreter ${live_dir}/test_fleet_live_table.py)
set_tests_properties(LiveTools.FleetLiveTable PROPERTIES LABELS unit TIMEOUT 120)
# tools/live_runs.sh's live_run_kept: a finished run kept, then its learner state pruned
# (a stand-in for `uabs live`: no SUMO).
add_test(NAME LiveTools.LiveRuns COMMAND Python3::Interpreter ${live_dir}/test_live_runs.py)
set_tests_properties(LiveTools.LiveRuns PROPERTIES LABELS unit TIMEOUT 120)
# tools/live_compare.py (a re-flown live run against a kept one) on synthetic folders.
add_test(NAME LiveTools.LiveCompare COMMAND Python3::Interpreter ${live_dir}/test_live_compare.py)
set_tests_properties(LiveTools.LiveCompare PROPERTIES LABELS unit TIMEOUT 120)
