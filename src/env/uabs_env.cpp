#include "uabs/env/uabs_env.hpp"

#include "uabs/core/error.hpp"

namespace uabs::env {

UabsEnv::UabsEnv(const TaskParams& params, traffic::TrafficSource& traffic)
    : params_(params), traffic_(traffic), channel_(params.radio), scheduler_(params.p_msg, params.c_max) {
  if (!params_.area.valid()) throw Error("task: the operating area is empty");
  if (!params_.area.contains(params_.uabs.startPosition())) throw Error("task: the UABS start lies outside the area");
  params_.radio.resolve();
  obs_.horizon = params_.horizon_steps;
  obs_.area = &params_.area;
}

void UabsEnv::reset(std::uint64_t env_seed, std::uint64_t traffic_seed) {
  channel_rng_.reseed(deriveSeed(env_seed, 1));
  packet_rng_.reseed(deriveSeed(env_seed, 2));
  traffic_.reset(traffic_seed);
  t_ = 0;
  uabs_ = params_.uabs.startPosition();
  links_.clear();
  packets_.made.clear();
  packets_.received.clear();
  packets_.deliverable = 0;
  packets_.received_count = 0;
  refreshObservation();
}

int UabsEnv::step(int action) {
  if (done()) throw Error("UABS environment: step() after the episode ended");
  if (action < 0 || action >= kNumActions) throw Error("UABS environment: action out of range");
  // eq. (2): p_u[t+1] = f(p_u[t], a[t]); p[t+1] from the traffic model.
  uabs_ = moveUabs(uabs_, action, params_.uabs.speed_mps, params_.step_s, params_.uabs.diagonal, params_.area);
  traffic_.step();
  ++t_;
  const auto& vehicles = traffic_.vehicles();
  links_.resize(vehicles.size());
  covered_.resize(vehicles.size());
  for (std::size_t g = 0; g < vehicles.size(); ++g) {
    links_[g] = channel_.link(uabs_, params_.uabs.altitude_m, vehicles[g].position, channel_rng_);
    covered_[g] = links_[g].covered ? 1 : 0;  // eq. (1)
  }
  scheduler_.collect(covered_, packet_rng_, packets_);  // eq. (3)
  refreshObservation();
  return packets_.received_count;
}

void UabsEnv::refreshObservation() {
  obs_.t = t_;
  obs_.uabs = uabs_;
  obs_.vehicles = &traffic_.vehicles();
}

}  // namespace uabs::env
