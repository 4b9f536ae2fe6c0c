#pragma once
/// \file sumo_task_stream.hpp
/// The paper's urban task streams on a SUMO scenario (library uabs_sumo): the K tasks of
/// a stream (synthetic ground users routed by SUMO, or the scenario's own vehicles at a
/// penetration rate), the net as the generator sees it, and the operating area. Needs only the configuration types; the simulation behind it is SumoTraffic
/// (sumo_traffic.hpp, which includes this header).

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/core/geometry.hpp"
#include "uabs/traffic/sumo_config.hpp"
#include "uabs/traffic/synthetic_demand.hpp"

namespace uabs::traffic {

/// Reads the net of a scenario through SUMO (edges, boundary). Starts and closes its own
/// simulation (with the configured backend).
NetInfo readNetInfo(const SumoConfig& sumo);

/// The paper's urban task stream on a scenario: K synthetic tasks from one seed, routed by
/// SUMO (one short simulation is started for the routing and closed again).
std::vector<SyntheticTask> generateSyntheticTasks(const SumoConfig& sumo, const SyntheticDemandConfig& demand, int k,
                                                  std::uint64_t seed);

/// One task of a stream: tau_0 (area, p_u[0], p_msg, ground users) and its traffic.
struct SumoTask {
  SyntheticTask task;         ///< area, uabs_start, p_msg; demand empty for GroundUsers::Scenario
  SumoTrafficConfig traffic;  ///< what makeSumoTraffic(traffic, T) needs
};

/// The K tasks of a stream. Synthetic: read from `tasks_file` if it exists, else generated
/// (routed by SUMO) and written there. Scenario: task i samples the scenario's vehicles at
/// the penetration rate with selection seed deriveSeed(seed, i) and draws p_u[0] and p_msg.
/// The area: traffic.area, else area_size centred in the net, else the net boundary.
std::vector<SumoTask> makeSumoTaskStream(const SumoTaskStreamConfig& config);

/// The operating area of a scenario: an area of size [w, h] centred in `net` and clipped
/// to it (so a side longer than the net's is the net's side, exactly), or the whole net
/// when `size` is null. The one home of this rule: the task streams (area_size) and
/// `uabs live` (live.area_size) both call it.
Area centredArea(const Area& net, const std::optional<std::array<double, 2>>& size);

/// The SumoTrafficConfig of one synthetic task over a scenario: demand, area, name; the
/// rest from `base` (its penetration rate is left as is, so background stays background).
SumoTrafficConfig synthesizedTaskConfig(const SumoTrafficConfig& base, const SyntheticTask& task);

}  // namespace uabs::traffic
