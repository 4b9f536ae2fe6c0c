uabs_add_test(test_cli SOURCES test_cli.cpp LIBS uabs_service uabs_experiment LABELS cli)
add_dependencies(test_cli uabs)
