#pragma once
/// \file sumo_task_stream.hpp
/// The paper's urban task stream (Section IV-B) on a SUMO scenario: K tasks, each with
/// its own operating area, UABS start p_u[0], p_msg and ground users (synthetic vehicles
/// between random edges, or the scenario's own at a penetration rate), as made by
/// traffic::makeSumoTaskStream. The rest of each task's parameters (T, C_max, radio,
/// UABS altitude and speed) are the configuration's.
///
/// SUMO seeds: episode n of task i runs SUMO with TaskInstance::trafficSeed(n), the same
/// for every method and experiment seed (`fixed`: the configured sumo_seed in every
/// episode; `per_episode`: one derived from it per episode).

#include <filesystem>
#include <memory>
#include <vector>

#include "uabs/env/task_stream.hpp"
#include "uabs/traffic/sumo_config.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

namespace uabs::env {

/// A task's SUMO traffic (traffic::SumoTrafficFactory) as the env's TrafficFactory.
class SumoTaskTraffic final : public TrafficFactory {
 public:
  SumoTaskTraffic(const traffic::SumoTrafficConfig& config, int horizon_steps) : inner_(config, horizon_steps) {}
  std::unique_ptr<traffic::TrafficSource> make() const override { return inner_.make(); }

 private:
  traffic::SumoTrafficFactory inner_;
};

class SumoTaskStream final : public TaskStream {
 public:
  /// `base` gives every task parameter the stream does not set. `config.k` is the
  /// number of tasks. Generates (routes) or reads the tasks now.
  SumoTaskStream(traffic::SumoTaskStreamConfig config, TaskParams base);

  int size() const override { return static_cast<int>(tasks_.size()); }
  TaskInstance task(int i) const override;
  void prepare(int i, int episodes) const override;

  const std::vector<traffic::SumoTask>& tasks() const noexcept { return tasks_; }

 private:
  traffic::SumoTaskStreamConfig config_;
  TaskParams base_;
  std::vector<traffic::SumoTask> tasks_;
  std::vector<std::shared_ptr<const TrafficFactory>> factories_;
};

}  // namespace uabs::env
