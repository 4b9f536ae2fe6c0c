# The layering: no include points up (tools/check_layers.py, with a self-test that it can
# fail), and the learn tests do not link SUMO (ldd of the binary).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME Layers.IncludesPointDown COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME Layers.CheckerFailsOnUpwardInclude COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_layers.py --self-test)
add_test(NAME Layers.LearnTestsDoNotLinkSumo
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/no_sumo_linked.sh $<TARGET_FILE:test_learn> $<TARGET_FILE:test_env>)
add_test(NAME Layers.NoSumoCheckSeesSumo
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/no_sumo_linked.sh --expect-sumo $<TARGET_FILE:test_serve>)
set_tests_properties(Layers.IncludesPointDown Layers.CheckerFailsOnUpwardInclude Layers.LearnTestsDoNotLinkSumo
  Layers.NoSumoCheckSeesSumo PROPERTIES LABELS unit)
