uabs_add_test(test_heldout SOURCES test_heldout.cpp LIBS uabs_experiment LABELS unit)
