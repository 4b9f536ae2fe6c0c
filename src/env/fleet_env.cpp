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
  const FleetConfig& f = params_.fleet;
  if (f.size < 1) throw Error("fleet.size: the fleet needs at least one UABS");
  if (f.starts.size() + 1 != static_cast<std::size_t>(f.size))
    throw Error("fleet.starts: U = " + std::to_string(f.size) + " needs the starts of UABS 1..U-1 (" +
                std::to_string(f.size - 1) + ", drawn per task by tasks::placeFleet or given), not " +
                std::to_string(f.starts.size()));
  if (!f.c_max.empty() && f.c_max.size() != static_cast<std::size_t>(f.size))
    throw Error("fleet.c_max: needs U = " + std::to_string(f.size) + " entries or none");
  const AssociationRule* rule = findAssociation(f.association);
  if (rule == nullptr)
    throw Error("fleet.association: unknown rule \"" + f.association + "\" (one of: " + associationNames() + ")");
  associate_ = rule->associate;
  starts_ = params_.fleetStarts();
  for (int u = 0; u < f.size; ++u) c_max_.push_back(f.cMaxOf(u, params_.c_max));
  if (const auto problem = startsProblem(starts_, params_.area, f.min_separation))
    throw Error(problem->key + ": " + problem->message);
  params_.radio.resolve();
  obs_.resize(starts_.size());
  for (std::size_t k = 0; k < obs_.size(); ++k) {
    obs_[k].horizon = params_.horizon_steps;
    obs_[k].area = &params_.area;
    obs_[k].agent = static_cast<int>(k);
    obs_[k].others.resize(obs_.size() - 1);
  }
  resetWorld(world_, starts_, c_max_, 0);
}

void FleetEnv::reset(std::uint64_t env_seed, std::uint64_t traffic_seed) {
  resetWorld(world_, starts_, c_max_, env_seed);
  traffic_.reset(traffic_seed);
  refreshObservations();
}

void FleetEnv::step(std::span<const int> actions) {
  if (done()) throw Error("UABS environment: step() after the episode ended");
  stepWorld(world_, actions, WorldModel{params_, *channel_, scheduler_, associate_}, traffic_);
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
