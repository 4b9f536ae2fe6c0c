// When a live window ends (window_cut.hpp).
#include "window_cut.hpp"

namespace uabs::live {

std::optional<Cut> windowCut(const CutState& s, const CutRules& r, const WindowStats& stats) {
  if (s.stepped) {
    if (s.failure) {
      std::string name = "sumo_failed";
      if (s.failure_kind == Failure::Closed && s.connect) name = "server_closed";
      if (s.failure_kind == Failure::Protocol) name = "peer_protocol_error";
      return Cut{name, Ending{name, *s.failure, true}};
    }
    if (s.reloaded) return Cut{"reloaded", std::nullopt};
    const bool no_vehicles = s.expected_vehicles == 0;
    if (no_vehicles || (s.end_s && s.sim_time_s + 0.5 * s.step_s >= *s.end_s))
      return Cut{"end", Ending{"simulation_end", no_vehicles ? "no vehicle is left or expected" : "SUMO's end time", true}};
    if (!s.filling && s.steps >= r.min_window_steps && stats.abrupt(r.abrupt_factor, r.abrupt_min_users))
      return Cut{"abrupt", std::nullopt};
  }
  if (s.done) return Cut{"length", std::nullopt};
  if (s.stop) return Cut{"stopped", Ending{"stopped", "stopped by a signal", false}};
  return std::nullopt;
}

}  // namespace uabs::live
