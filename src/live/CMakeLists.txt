# uabs_live: `uabs live`, the online co-simulation (docs/live.md).
add_library(uabs_live STATIC live.cpp live_settings.cpp live_learner.cpp learner_set.cpp window_task.cpp)
target_link_libraries(uabs_live PUBLIC uabs_service uabs_sumo Threads::Threads PRIVATE uabs_warnings spdlog::spdlog)
# The live loop's parts: its log lines and the window-cut rule.
target_sources(uabs_live PRIVATE live_lines.cpp window_cut.cpp)
# The watched worker process of the command (supervisor.hpp).
target_sources(uabs_live PRIVATE live_supervisor.cpp)
# Over K ranks: MPI or virtual ranks in threads, the rounds of the shared theta^0 (live_ranks.hpp).
target_sources(uabs_live PRIVATE live_ranks.cpp rank_exchange.cpp)
target_link_libraries(uabs_live PUBLIC uabs_dist)
# The methods of one UABS or a fleet (fleet.size > 1): their sets, their window flight, their learning (window_methods.hpp).
target_sources(uabs_live PRIVATE fleet_set.cpp window_flyer.cpp one_uabs_methods.cpp fleet_methods.cpp)
