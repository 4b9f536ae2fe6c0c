#include "uabs/runner/live_view_observer.hpp"

#include "uabs/env/fleet_env.hpp"
#include "uabs/traffic/live_view.hpp"

namespace uabs::runner {

double coverageRadius(const radio::ChannelModel& channel, double altitude_m) {
  double lo = 0.0;
  double hi = channel.maxRangeM();
  if (channel.coverageProbability(lo, altitude_m) < 0.5) return 0.0;
  for (int k = 0; k < 60; ++k) {  // coverage probability falls with distance: bisect
    const double mid = 0.5 * (lo + hi);
    (channel.coverageProbability(mid, altitude_m) >= 0.5 ? lo : hi) = mid;
  }
  return lo;
}

void LiveViewObserver::onReset(const env::UabsEnv& env) {
  radius_ = coverageRadius(env.channel(), env.params().uabs.altitude_m);
  show(env);
}

void LiveViewObserver::onStep(const env::UabsEnv& env, int, int, int) { show(env); }

void LiveViewObserver::show(const env::UabsEnv& env) {
  auto* view = env.traffic().liveView();
  if (view == nullptr) return;
  covered_.clear();
  const auto& frame = env.traffic().vehicles();
  const auto& links = env.links();
  for (std::size_t g = 0; g < links.size() && g < frame.size(); ++g)
    if (links[g].covered) covered_.push_back(frame[g].id);
  view->show(env.uabsPosition(), radius_, covered_);
}

void FleetLiveViewObserver::onReset(const env::FleetEnv& env) {
  radius_ = coverageRadius(env.channel(), env.params().uabs.altitude_m);
  show(env);
}

void FleetLiveViewObserver::onStep(const env::FleetEnv& env, int, std::span<const int>) { show(env); }

void FleetLiveViewObserver::show(const env::FleetEnv& env) {
  auto* view = env.traffic().liveView();
  if (view == nullptr) return;
  const auto U = static_cast<std::size_t>(env.agents());
  const auto& frame = env.traffic().vehicles();
  served_.resize(U);
  marks_.resize(U);
  for (std::size_t u = 0; u < U; ++u) {
    const auto& a = env.agent(static_cast<int>(u));
    served_[u].clear();
    for (std::size_t g = 0; g < a.served.size() && g < frame.size(); ++g)
      if (a.served[g] != 0) served_[u].push_back(frame[g].id);
    marks_[u] = {a.position, radius_, served_[u]};
  }
  view->showFleet(marks_);
}

}  // namespace uabs::runner
