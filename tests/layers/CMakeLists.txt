# The layering: no include points up and each layer declares only its own namespace
# (tools/check_layers.py, with self-tests that both checks can fail), no function is over 80
# lines unless allowed (tools/long_functions.py, likewise), and the learn tests do not link
# SUMO (ldd of the binary).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME Layers.IncludesPointDown COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME Layers.CheckerFailsOnUpwardInclude COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_layers.py --self-test)
add_test(NAME Layers.NamespacesMatchLayers
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_layers.py --namespaces ${PROJECT_SOURCE_DIR})
add_test(NAME Layers.CheckerFailsOnForeignNamespace
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_layers.py --namespaces --self-test)
add_test(NAME Layers.NoLongFunctions
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/long_functions.py --check ${PROJECT_SOURCE_DIR})
add_test(NAME Layers.LongFunctionCheckFindsThem
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/long_functions.py --self-test)
add_test(NAME Layers.LearnTestsDoNotLinkSumo
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/no_sumo_linked.sh $<TARGET_FILE:test_learn> $<TARGET_FILE:test_env>)
add_test(NAME Layers.NoSumoCheckSeesSumo
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/no_sumo_linked.sh --expect-sumo $<TARGET_FILE:test_serve>)
set_tests_properties(Layers.IncludesPointDown Layers.CheckerFailsOnUpwardInclude Layers.NamespacesMatchLayers
  Layers.CheckerFailsOnForeignNamespace Layers.NoLongFunctions Layers.LongFunctionCheckFindsThem
  Layers.LearnTestsDoNotLinkSumo Layers.NoSumoCheckSeesSumo PROPERTIES LABELS unit)
