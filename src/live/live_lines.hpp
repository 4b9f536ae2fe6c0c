#pragma once
// Internal to `uabs live`: what a window's flight gives, and the loop's log lines
// (live/run.jsonl, live/windows.jsonl; docs/live.md, "Reading the logs") and progress.

#include <iosfwd>

#include "live_settings.hpp"
#include "uabs/live/live.hpp"
#include "uabs/traffic/live_traffic.hpp"
#include "window_cut.hpp"
#include "window_stats.hpp"
#include "window_task.hpp"

namespace uabs::live {

class LiveLearner;  // live_learner.hpp

/// One UABS of a fleet over a window (windows.jsonl's "uabs" columns).
struct UabsFlight {
  double packets = 0.0;
  double coverage = 0.0;  ///< its covered GUE-steps / active GUE-steps
  double served = 0.0;    ///< the GUE-steps it served / active GUE-steps
  Vec2 start = Vec2::Zero();
  Vec2 end = Vec2::Zero();
  std::int64_t separation_hovers = 0;
};

/// One window as flown: its task (the facts; the trace once it is taken), the live
/// episode's totals and what the loop measured.
struct Flight {
  WindowTask task;
  Cut cut;
  int steps = 0;
  double packets = 0.0;
  double coverage = 0.0;
  Vec2 end_position = Vec2::Zero();
  WindowStats stats;
  double wall_s = 0.0;
  bool learnable = false;  ///< at least live.min_window_steps steps
  std::vector<UabsFlight> uabs;  ///< a fleet's UABS (empty: one UABS); packets and coverage are then the fleet's
};

/// run.jsonl's start line before the simulation starts: mode, scenario, seed, resume point.
config::Json startLine(const LiveSettings& s, int learned, int last_learned, const ResumePoint& resume,
                       std::size_t pending);
/// The start line's "sumo": the simulation that really ran.
config::Json simulationJson(const traffic::LiveFacts& facts, const std::string& describe, double begin_s);
config::Json areaJson(const Area& area);

/// windows.jsonl's line of a window, without its "lag": a fleet's has the fleet's totals in
/// the one-UABS keys and per-UABS columns under "uabs".
config::Json windowLine(const Flight& f, const runner::LiveConfig& live, double warmup_s);
/// The keys every window line has (a fleet's "start" and "end_position" are UABS 0's).
config::Json windowLineOfOne(const Flight& f, const runner::LiveConfig& live, double warmup_s);
/// The "lag" of a window's line, read before the window is queued.
config::Json lagJson(const LiveLearner& learner, const Flight& f);
/// One progress line of a window.
void progressLine(std::ostream& out, const Flight& f, const std::string& deployed, const LiveLearner& learner);

/// What run.jsonl's end line reports besides the result.
struct RunTotals {
  double simulated_s = 0.0;  ///< this run
  double loop_s = 0.0;       ///< wall seconds of the loop
  double wall_s = 0.0;       ///< wall seconds until the learner finished
  const WindowStats* steps = nullptr;
  std::optional<std::string> learner_failure;
};
config::Json endLine(const Ending& ending, const LiveResult& result, const RunTotals& totals);
/// run.jsonl's end line when the simulation did not start (or the worker process died:
/// supervisor.hpp): the cause and the message only.
config::Json startFailedLine(const std::string& message, const std::string& cause = "sumo_failed");

}  // namespace uabs::live
