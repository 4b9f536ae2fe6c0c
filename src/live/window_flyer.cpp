// The live window's stepping, for one UABS or a fleet (window_flyer.hpp).
#include "window_flyer.hpp"

#include <type_traits>

#include "uabs/core/error.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/env/fleet.hpp"

namespace uabs::live {

namespace {

constexpr std::uint64_t kLiveFleetStream = 0xF1EE71FE;

/// One window's stepping: an environment and the episode stepper over it; `Finish` turns
/// the stepper's experience into the flight's totals.
template <class Env, class Stepper, class Finish>
class StepperFlyer final : public WindowFlyer {
 public:
  template <class Actor, class Observer>
  StepperFlyer(const env::TaskParams& p, traffic::TrafficSource& traffic, const env::StateEncoder& encoder, Actor& actor,
               const env::EpisodeSeeds& seeds, Observer* observer)
      : env_(p, traffic), stepper_(env_, encoder, actor, seeds, observer) {}
  void step() override { stepper_.step(); }
  int steps() const override { return stepper_.steps(); }
  bool done() const override { return stepper_.done(); }
  std::vector<Vec2> finish(Flight& f) override { return Finish{}(env_, stepper_.finish(), f); }

 private:
  Env env_;
  Stepper stepper_;
};

struct FinishOne {
  std::vector<Vec2> operator()(const env::UabsEnv& env, const env::Experience& e, Flight& f) const {
    f.packets = e.packets();
    f.coverage = e.coverageRatio();
    f.end_position = env.uabsPosition();
    return {f.end_position};
  }
};

struct FinishFleet {
  std::vector<Vec2> operator()(const env::FleetEnv& env, const std::vector<env::Experience>& e, Flight& f) const {
    std::vector<Vec2> ends;
    f.packets = 0.0;
    for (int u = 0; u < env.agents(); ++u) {
      const env::Experience& x = e[static_cast<std::size_t>(u)];
      UabsFlight one;
      one.packets = x.packets();
      one.coverage = x.coverageRatio();
      one.served = x.servedRatio();
      one.start = x.trajectory.front();
      one.end = env.agent(u).position;
      one.separation_hovers = x.held_steps;
      f.packets += one.packets;
      ends.push_back(one.end);
      f.uabs.push_back(one);
    }
    f.coverage = env::fleetServedRatio(e);  // the fleet's: each GUE has at most one server
    f.end_position = ends.front();
    return ends;
  }
};

/// The deployed policy: its actor, and the flyer that steps a window with it.
template <class Actor, class Flyer>
class ActorPolicy final : public DeployedPolicy {
 public:
  explicit ActorPolicy(std::unique_ptr<Actor> actor) : actor_(std::move(actor)) {}
  std::unique_ptr<WindowFlyer> flyer(const env::TaskParams& p, traffic::TrafficSource& traffic,
                                     const env::StateEncoder& encoder, const env::EpisodeSeeds& seeds,
                                     const FlyerObservers& observers) override {
    if constexpr (std::is_same_v<Actor, env::FleetActor>)
      return std::make_unique<Flyer>(p, traffic, encoder, *actor_, seeds, observers.fleet);
    else
      return std::make_unique<Flyer>(p, traffic, encoder, *actor_, seeds, observers.one);
  }

 private:
  std::unique_ptr<Actor> actor_;
};

using OneUabsFlyer = StepperFlyer<env::UabsEnv, env::EpisodeStepper, FinishOne>;
using FleetFlyer = StepperFlyer<env::FleetEnv, env::FleetEpisodeStepper, FinishFleet>;

}  // namespace

std::unique_ptr<DeployedPolicy> deployedPolicy(std::unique_ptr<env::Actor> actor) {
  return std::make_unique<ActorPolicy<env::Actor, OneUabsFlyer>>(std::move(actor));
}

std::unique_ptr<DeployedPolicy> deployedPolicy(std::unique_ptr<env::FleetActor> actor) {
  return std::make_unique<ActorPolicy<env::FleetActor, FleetFlyer>>(std::move(actor));
}

std::vector<Vec2> fleetPositions(const env::FleetConfig& fleet, const Area& area, const Vec2& first,
                                 const std::vector<Vec2>& resumed, std::uint64_t seed) {
  const auto U = static_cast<std::size_t>(fleet.size);
  if (U <= 1) return {first};
  bool resumable = resumed.size() == U;
  for (const auto& p : resumed) resumable = resumable && area.contains(p);
  if (resumable) return resumed;
  std::vector<Vec2> out{first};
  if (!fleet.starts.empty()) {
    for (const auto& s : fleet.starts) out.emplace_back(s[0], s[1]);
    if (const auto problem = env::startsProblem(out, area, fleet.min_separation))
      throw ConfigError("uabs live (its operating area)", problem->key, problem->message);
    return out;
  }
  try {
    for (const Vec2& p : env::drawOtherStarts(area, first, fleet.size, fleet.min_separation,
                                              deriveSeed(seed, kLiveFleetStream)))
      out.push_back(p);
  } catch (const Error& e) {
    throw ConfigError("uabs live", "fleet.min_separation", e.what());
  }
  return out;
}

}  // namespace uabs::live
