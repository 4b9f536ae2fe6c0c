add_library(uabs_learn STATIC returns.cpp optimizer.cpp reinforce.cpp actors.cpp experience_store.cpp comps.cpp
  policy_learner.cpp comps_learner.cpp method.cpp)
target_link_libraries(uabs_learn PUBLIC uabs_policy uabs_env PRIVATE uabs_warnings)
