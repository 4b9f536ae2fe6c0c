#pragma once
/// \file task.hpp
/// The one home of "a task": tau_0^i = [p_u[0], tau] (Section II-A), i.e. the UABS start
/// and a traffic pattern, with every parameter its episodes share (env::TaskParams), a
/// factory for its traffic and the SUMO seed of each episode. Every way of getting tasks
/// (the experiment's streams, a spool file of `uabs serve`, the `--scenario` generator)
/// ends in a TaskInstance; task kinds (task_kinds.hpp) are the ways.
///
/// Its traffic is a traffic::TrafficFactory (traffic_factory.hpp): every (seed, method)
/// pair running in parallel gets its own source over the same traffic (the same scripted
/// pattern, or the same SUMO trace).

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "uabs/env/task.hpp"
#include "uabs/traffic/traffic_factory.hpp"

namespace uabs::tasks {

/// Task i of a stream, or one task of the service.
struct TaskInstance {
  int index = 0;                           ///< i: its place in the learner's stream
  std::string id;                          ///< stable name ("toy-clockwise", "scenario-0007", a spool file name)
  std::string kind;                        ///< the task kind that made it (task_kinds.hpp)
  std::optional<int> ground_users;         ///< G, when the task fixes its ground users
  std::optional<double> penetration_rate;  ///< the scenario's own vehicles at this rate (G varies)
  env::TaskParams params;                  ///< area, horizon T, p_u[0], p_msg, C_max, radio, UABS
  std::shared_ptr<const traffic::TrafficFactory> traffic;  ///< a new source for each runner of the task
  bool fixed_traffic = true;               ///< the same traffic in every episode (one SUMO seed)
  std::uint64_t traffic_seed = 0;          ///< SUMO --seed of episode 0 (of every episode when fixed)
  nlohmann::ordered_json details = nlohmann::ordered_json::object();  ///< kind-specific facts for the logs

  /// The SUMO --seed that episode n really runs with (the value a user passes to `sumo --seed`).
  std::uint64_t trafficSeed(int episode) const;
  /// What the logs record about the task: kind, the details, G or the penetration rate,
  /// p_u[0], p_msg.
  nlohmann::ordered_json description() const;
};

class TaskStream {
 public:
  virtual ~TaskStream() = default;
  /// Number of tasks K.
  virtual int size() const = 0;
  /// Task i, 0 <= i < size(). May be called from several threads.
  virtual TaskInstance task(int i) const = 0;
  /// Does the expensive work of task i's traffic ahead of time (a recorded stream
  /// records the traces of its first `episodes` episodes). Optional; single-threaded.
  virtual void prepare(int /*i*/, int /*episodes*/) const {}
};

/// The fleet of a task (docs/model.md, "Fleet"): with fleet.size = U > 1 and no
/// fleet.starts given, draws p_u[0] of UABS 1..U-1 into params.fleet.starts, uniformly in
/// the task's area and at least fleet.min_separation from every other start
/// (env::drawOtherStarts), from the task's own seed fleetStartSeed(); UABS 0 keeps the
/// start its kind drew (the paper's). Given starts are checked (inside the area, apart).
/// U = 1: nothing. Idempotent. ConfigError naming fleet.* on an impossible layout.
void placeFleet(TaskInstance& task);

/// The seed of a task's fleet starts: derived from its id, its SUMO seed and (SUMO kinds)
/// its generator seed, in a stream of its own, so no other draw of the task moves.
std::uint64_t fleetStartSeed(const TaskInstance& task);

/// `inner` with placeFleet applied to every task it returns.
std::unique_ptr<TaskStream> withFleet(std::unique_ptr<TaskStream> inner);

/// What a run folder's tasks.json says about a stream (the experiment's, the held-out
/// tasks'): per task its description with its index, id, whether its traffic is the same
/// in every episode and the SUMO seed of episode 0.
nlohmann::ordered_json streamDescription(const TaskStream& stream);

}  // namespace uabs::tasks
