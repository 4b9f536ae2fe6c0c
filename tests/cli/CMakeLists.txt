uabs_add_test(test_cli SOURCES test_cli.cpp LIBS uabs_service uabs_experiment LABELS cli)
add_dependencies(test_cli uabs)
uabs_add_test(test_experiment_phases SOURCES test_experiment_phases.cpp LIBS uabs_service LABELS cli)
add_dependencies(test_experiment_phases uabs)
