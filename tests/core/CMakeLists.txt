uabs_add_test(test_core SOURCES test_config_fields.cpp test_files.cpp test_rng.cpp test_progress.cpp LIBS uabs_core)
