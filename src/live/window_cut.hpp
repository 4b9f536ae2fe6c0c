#pragma once
// Internal to `uabs live`: when a window ends, and whether the run ends with it
// (docs/live.md, "Early cut" and "The end"). A pure function of what the loop knows.

#include <optional>
#include <string>

#include "window_stats.hpp"

namespace uabs::live {

/// The end of a run: why, and whether the learner may finish what is queued.
struct Ending {
  std::string cause;  ///< windows, simulation_end, server_closed, stopped, sumo_failed, peer_protocol_error, learner_failed
  std::string message;
  bool drain = true;
};

/// What kind of failure a failed step was.
enum class Failure {
  Simulation,  ///< the simulation failed (SUMO's error)
  Closed,      ///< the connection ended: the server closed it or died
  NoAnswer,    ///< no answer within the step timeout (the connection was cut)
  Protocol,    ///< the server sent what is no TraCI answer (the connection was cut)
};

/// What the loop knows when it asks whether the window goes on: before each step and after
/// the last one. The `after a step` facts are read after the step (and its pacing).
struct CutState {
  bool stepped = false;                ///< a step was tried since the window began
  std::optional<std::string> failure;  ///< that step failed: the simulation's message
  Failure failure_kind = Failure::Simulation;
  bool connect = false;                ///< joined a server (a closed connection is its ending)
  bool reloaded = false;               ///< the simulation's clock went back during that step
  int expected_vehicles = -1;          ///< the simulation's, after that step
  double sim_time_s = 0.0;             ///< the simulation's clock after that step
  double step_s = 1.0;
  std::optional<double> end_s;         ///< the simulation's end time
  int steps = 0;                       ///< steps of the window
  bool done = false;                   ///< T steps flown
  bool stop = false;                   ///< a stop was asked for
  /// The run's first window, begun with no ground user in the area: a simulation that
  /// starts empty (e.g. joined at t = 0) fills up, and a rise from nothing has no level
  /// before it to compare with; no abrupt cut in that window.
  bool filling = false;
};

struct CutRules {
  int min_window_steps = 60;  ///< live.min_window_steps: no abrupt cut before
  double abrupt_factor = 2.0;
  int abrupt_min_users = 5;
};

struct Cut {
  std::string name;              ///< length, stopped, sumo_failed, server_closed, peer_protocol_error, reloaded, end, abrupt
  std::optional<Ending> ending;  ///< set when the run ends with this window
};

/// The window's cut, or none when it goes on. In this order: after a step, its failure
/// (a protocol violation: peer_protocol_error; a closed connection in connect mode:
/// server_closed; else sumo_failed), a reload (reloaded), the simulation's end (no vehicle left or
/// expected, or its end time within half a step: end), an abrupt change of the ground
/// users in `stats` from min_window_steps steps on, unless `filling` (abrupt); then T
/// steps (length); then a stop (stopped).
std::optional<Cut> windowCut(const CutState& s, const CutRules& r, const WindowStats& stats);

}  // namespace uabs::live
