#pragma once
// Internal to `uabs live`: a flown window, as the live loop hands it to the learner (the
// record of what flew; its TaskInstance is made from it by taskInstance()), and its file
// pair in <state>/windows/ (kept until the window is learned).

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/core/geometry.hpp"
#include "uabs/env/uabs_env.hpp"
#include "uabs/tasks/task.hpp"
#include "uabs/traffic/trace.hpp"

namespace uabs::live {

struct WindowTask {
  int window = 0;                  ///< w: its place in the stream (across restarts)
  std::shared_ptr<const traffic::Trace> trace;
  Vec2 start = Vec2::Zero();       ///< p_u[0]: where the live UABS was when the window began
  std::vector<Vec2> others;        ///< a fleet's UABS 1..U-1 at the window's begin (empty: one UABS)
  env::EpisodeSeeds seeds;         ///< the live episode's seeds (every method is replayed with them)
  int policy_version = 0;          ///< windows learned when the policy that flew was handed over
  double live_packets = 0.0;       ///< what the deployed policy collected live
  double sim_begin_s = 0.0;        ///< SUMO's clock at the window's frame 0 and last frame
  double sim_end_s = 0.0;
  double elapsed_end_s = 0.0;      ///< simulated seconds since window 0 of the stream began, at its end
  std::string cut;                 ///< why it ended: length, abrupt, reloaded, end, stopped, sumo_failed
  std::uint64_t sumo_seed = 0;
  bool restored = false;           ///< pending when the last run ended: learned first, never skipped for the backlog
  std::chrono::steady_clock::time_point queued_at{};

  config::Json facts() const;      ///< everything but the trace (the .json of the file pair)
  static WindowTask fromFacts(const config::Json& j, const std::string& file);

  /// The window as the learners' task i: "window-<w>" of kind live over `params` (the
  /// live area and task parameters) with p_u[0] where it began and T its trace's steps,
  /// its trace replayed with the SUMO seed it ran with, the scenario's own vehicles at
  /// `penetration_rate` as ground users. The one place a window becomes a TaskInstance.
  tasks::TaskInstance taskInstance(int i, const env::TaskParams& params, std::optional<double> penetration_rate) const;
  /// What names window w as task i in the logs: index i, id "window-<w>", kind live (the
  /// step log names the live window so; taskInstance() starts from it).
  static tasks::TaskInstance identity(int i, int window);
};

/// <state>/windows/window-<w>.uabstrace and .json: the trace first, then the facts (the
/// facts file is the commit point: a window without one was not finished).
void saveWindow(const std::filesystem::path& folder, const WindowTask& w);
void removeWindow(const std::filesystem::path& folder, int window);
/// The finished windows in the folder with w > after, in order (traces loaded).
std::vector<WindowTask> pendingWindows(const std::filesystem::path& folder, int after);

}  // namespace uabs::live
