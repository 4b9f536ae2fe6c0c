uabs_add_test(test_env SOURCES test_action.cpp test_encoder.cpp test_uabs_env.cpp test_fleet_env.cpp test_fleet_model.cpp test_world_reference.cpp
              LIBS uabs_env)
