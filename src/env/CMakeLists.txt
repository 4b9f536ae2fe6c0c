add_library(uabs_env STATIC action.cpp state_encoder.cpp world.cpp association.cpp
                            association_best_snr.cpp association_nearest.cpp fleet_starts.cpp fleet_env.cpp uabs_env.cpp experience.cpp
                            fleet_episode.cpp toy.cpp)
target_link_libraries(uabs_env PUBLIC uabs_traffic uabs_radio PRIVATE uabs_warnings)
