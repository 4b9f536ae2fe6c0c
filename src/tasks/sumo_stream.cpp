// The stream of scenario kind "sumo": the paper's urban task stream (Section IV-B) on a
// SUMO scenario, K tasks each with its own area, p_u[0], p_msg and ground users
// (synthetic vehicles between random edges, or the scenario's own at a penetration
// rate), as made by traffic::makeSumoTaskStream; everything else is the configuration's.

#include "sumo_task.hpp"
#include "uabs/core/error.hpp"

namespace uabs::tasks {

namespace {

class SumoTaskStream final : public TaskStream {
 public:
  SumoTaskStream(traffic::SumoTaskStreamConfig config, env::TaskParams base)
      : config_(std::move(config)), base_(std::move(base)) {
    if (config_.traffic.sumo.step_length_s != base_.step_s)
      throw ConfigError("", "scenario.sumo.traffic.sumo.step_length_s",
                        "must equal task.step_s (" + std::to_string(base_.step_s) + " s)");
    for (const auto& t : traffic::makeSumoTaskStream(config_)) tasks_.push_back(sumoTaskInstance(t, base_, {}));
  }

  int size() const override { return static_cast<int>(tasks_.size()); }

  TaskInstance task(int i) const override {
    TaskInstance t = tasks_.at(static_cast<std::size_t>(i));
    t.index = i;
    char id[64];
    std::snprintf(id, sizeof id, "%s-%04d",
                  config_.ground_users == traffic::GroundUsers::Synthetic ? "synthetic" : "scenario", i);
    t.id = id;
    return t;
  }

  void prepare(int i, int episodes) const override {
    if (config_.traffic.mode != traffic::TrafficMode::Replay) return;
    const TaskInstance t = task(i);
    const auto source = t.traffic->make();
    const int n = t.fixed_traffic ? 1 : episodes;
    for (int e = 0; e < n; ++e) source->reset(t.trafficSeed(e));  // records each SUMO seed once
  }

 private:
  traffic::SumoTaskStreamConfig config_;
  env::TaskParams base_;
  std::vector<TaskInstance> tasks_;
};

}  // namespace

std::unique_ptr<TaskStream> makeSumoStream(const StreamContext& c) {
  traffic::SumoTaskStreamConfig s = *c.scenario->sumo;
  s.k = c.tasks;
  return std::make_unique<SumoTaskStream>(std::move(s), *c.task);
}

}  // namespace uabs::tasks
