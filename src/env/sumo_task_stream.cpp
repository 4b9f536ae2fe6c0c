#include "uabs/env/sumo_task_stream.hpp"

#include "uabs/core/error.hpp"

namespace uabs::env {

SumoTaskStream::SumoTaskStream(traffic::SumoTaskStreamConfig config, TaskParams base)
    : config_(std::move(config)), base_(std::move(base)) {
  // The stream decides each episode's SUMO seed (TaskInstance::trafficSeed) and hands it
  // over; the configured policy only says whether it changes between episodes.
  traffic::SumoTaskStreamConfig c = config_;
  c.traffic.seed_policy = traffic::SumoSeedPolicy::Given;
  if (c.traffic.sumo.step_length_s != base_.step_s)
    throw ConfigError("", "scenario.sumo.traffic.sumo.step_length_s",
                      "must equal task.step_s (" + std::to_string(base_.step_s) + " s)");
  tasks_ = traffic::makeSumoTaskStream(c);
  for (const auto& t : tasks_) factories_.push_back(std::make_shared<SumoTaskTraffic>(t.traffic, base_.horizon_steps));
}

TaskInstance SumoTaskStream::task(int i) const {
  const traffic::SumoTask& t = tasks_.at(static_cast<std::size_t>(i));
  TaskInstance out;
  out.index = i;
  char id[64];
  std::snprintf(id, sizeof id, "%s-%04d", config_.ground_users == traffic::GroundUsers::Synthetic ? "synthetic" : "scenario", i);
  out.id = id;
  out.params = base_;
  out.params.area = t.task.area;
  out.params.uabs.start = t.task.uabs_start;
  out.params.p_msg = t.task.p_msg;
  out.traffic = factories_.at(static_cast<std::size_t>(i));
  out.fixed_traffic = config_.traffic.seed_policy == traffic::SumoSeedPolicy::Fixed;
  out.traffic_seed = config_.traffic.sumo_seed;
  out.description = traffic::taskDescription(t);
  out.description["seed_policy"] = config::enumName(config_.traffic.seed_policy);
  return out;
}

void SumoTaskStream::prepare(int i, int episodes) const {
  const TaskInstance t = task(i);
  if (config_.traffic.mode != traffic::TrafficMode::Replay) return;
  const auto source = t.traffic->make();
  const int n = t.fixed_traffic ? 1 : episodes;
  for (int e = 0; e < n; ++e) source->reset(t.trafficSeed(e));  // records each SUMO seed once
}

}  // namespace uabs::env
