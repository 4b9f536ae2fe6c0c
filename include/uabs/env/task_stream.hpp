#pragma once
/// \file task_stream.hpp
/// The sequence of tasks tau_0^i, i = 0, 1, ... that a continual learner meets. Each task
/// carries its parameters (UABS start, area, radio, ...) and a factory for its traffic,
/// so that every (seed, method) pair running in parallel gets its own traffic source over
/// the same traffic (the same scripted pattern, or the same recorded SUMO trace).

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "uabs/env/task.hpp"
#include "uabs/env/toy.hpp"
#include "uabs/traffic/scripted_traffic.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::env {

/// Makes traffic sources for one task (thread-safe: make() may be called concurrently).
class TrafficFactory {
 public:
  virtual ~TrafficFactory() = default;
  virtual std::unique_ptr<traffic::TrafficSource> make() const = 0;
};

/// Scripted traffic (the toy, a scripted task file): every make() is a new ScriptedTraffic
/// over the same pattern.
class ScriptedTrafficFactory final : public TrafficFactory {
 public:
  explicit ScriptedTrafficFactory(std::vector<traffic::ScriptedVehicle> vehicles, double step_s = 1.0)
      : vehicles_(std::move(vehicles)), step_s_(step_s) {}
  std::unique_ptr<traffic::TrafficSource> make() const override {
    return std::make_unique<traffic::ScriptedTraffic>(vehicles_, step_s_);
  }

 private:
  std::vector<traffic::ScriptedVehicle> vehicles_;
  double step_s_;
};

/// Task i of a stream.
struct TaskInstance {
  int index = 0;
  std::string id;                  ///< stable name ("toy-cw", "default-0007", a spool file name, ...)
  TaskParams params;               ///< with p_u[0] of this task
  std::shared_ptr<const TrafficFactory> traffic;
  bool fixed_traffic = true;       ///< the same traffic in every episode (one SUMO seed)
  std::uint64_t traffic_seed = 0;  ///< SUMO --seed (of episode 0 when not fixed)
  nlohmann::ordered_json description;  ///< what the logs record about the task (G, source, ...)

  /// The SUMO seed of episode n.
  std::uint64_t trafficSeed(int episode) const;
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

/// The toy stream of Section IV-A: clockwise and counter-clockwise tasks alternating.
class ToyTaskStream final : public TaskStream {
 public:
  ToyTaskStream(ToyConfig toy, TaskParams params, int tasks);
  int size() const override { return tasks_; }
  TaskInstance task(int i) const override;

 private:
  ToyConfig toy_;
  TaskParams params_;
  int tasks_;
  std::shared_ptr<const TrafficFactory> clockwise_;
  std::shared_ptr<const TrafficFactory> counter_clockwise_;
};

}  // namespace uabs::env
