uabs_add_test(test_learn SOURCES test_reinforce.cpp test_comps_gradient.cpp test_methods.cpp test_experience_store.cpp test_centroid.cpp test_ppo.cpp test_comps_variants.cpp test_fleet_learner.cpp test_fleet_references.cpp
  LIBS uabs_learn)
