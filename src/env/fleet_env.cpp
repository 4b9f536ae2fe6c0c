#include "uabs/env/fleet_env.hpp"

#include <string>

#include "uabs/core/error.hpp"

namespace uabs::env {

FleetEnv::FleetEnv(const TaskParams& params, traffic::TrafficSource& traffic)
    : params_(params),
      traffic_(traffic),
      channel_(radio::makeChannelModel(params.radio)),
      scheduler_(params.p_msg, params.c_max) {
  if (!params_.area.valid()) throw Error("task: the operating area is empty");
  const UabsConfig& u = params_.uabs;
  if (u.count < 1) throw Error("task: the fleet needs at least one UABS");
  if (!u.other_starts.empty() && u.other_starts.size() + 1 != static_cast<std::size_t>(u.count))
    throw Error("task: uabs.other_starts needs U - 1 = " + std::to_string(u.count - 1) + " entries or none");
  starts_ = u.startPositions();
  if (!params_.area.contains(starts_[0])) throw Error("task: the UABS start lies outside the area");
  for (std::size_t k = 1; k < starts_.size(); ++k)
    if (!params_.area.contains(starts_[k])) throw Error("task: the start of UABS " + std::to_string(k) + " lies outside the area");
  params_.radio.resolve();
  obs_.resize(starts_.size());
  for (std::size_t k = 0; k < obs_.size(); ++k) {
    obs_[k].horizon = params_.horizon_steps;
    obs_[k].area = &params_.area;
    obs_[k].agent = static_cast<int>(k);
    obs_[k].others.resize(obs_.size() - 1);
  }
  resetWorld(world_, starts_, 0);
}

void FleetEnv::reset(std::uint64_t env_seed, std::uint64_t traffic_seed) {
  resetWorld(world_, starts_, env_seed);
  traffic_.reset(traffic_seed);
  refreshObservations();
}

void FleetEnv::step(std::span<const int> actions) {
  if (done()) throw Error("UABS environment: step() after the episode ended");
  stepWorld(world_, actions, WorldModel{params_, *channel_, scheduler_}, traffic_);
  refreshObservations();
}

void FleetEnv::refreshObservations() {
  for (std::size_t k = 0; k < obs_.size(); ++k) {
    Observation& o = obs_[k];
    o.t = world_.t;
    o.uabs = world_.agents[k].position;
    o.vehicles = &traffic_.vehicles();
    std::size_t j = 0;
    for (std::size_t other = 0; other < world_.agents.size(); ++other)
      if (other != k) o.others[j++] = world_.agents[other].position;
  }
}

}  // namespace uabs::env
