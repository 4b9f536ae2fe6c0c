// The live window's stepping, for one UABS or a fleet (window_flyer.hpp).
#include "window_flyer.hpp"

#include "uabs/core/error.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/env/fleet.hpp"

namespace uabs::live {

namespace {

constexpr std::uint64_t kLiveFleetStream = 0xF1EE71FE;

double ratio(std::int64_t part, std::int64_t whole) {
  return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : 0.0;
}

class OneUabsFlyer final : public WindowFlyer {
 public:
  OneUabsFlyer(const env::TaskParams& p, traffic::TrafficSource& traffic, const env::StateEncoder& encoder,
               env::Actor& actor, const env::EpisodeSeeds& seeds, env::StepObserver* observer)
      : env_(p, traffic), stepper_(env_, encoder, actor, seeds, observer) {}
  void step() override { stepper_.step(); }
  int steps() const override { return stepper_.steps(); }
  bool done() const override { return stepper_.done(); }
  std::vector<Vec2> finish(Flight& f) override {
    const env::Experience e = stepper_.finish();
    f.packets = e.packets();
    f.coverage = e.coverageRatio();
    f.end_position = env_.uabsPosition();
    return {f.end_position};
  }

 private:
  env::UabsEnv env_;
  env::EpisodeStepper stepper_;
};

class FleetFlyer final : public WindowFlyer {
 public:
  FleetFlyer(const env::TaskParams& p, traffic::TrafficSource& traffic, const env::StateEncoder& encoder,
             env::FleetActor& actor, const env::EpisodeSeeds& seeds, env::FleetObserver* observer)
      : env_(p, traffic), stepper_(env_, encoder, actor, seeds, observer) {}
  void step() override { stepper_.step(); }
  int steps() const override { return stepper_.steps(); }
  bool done() const override { return stepper_.done(); }
  std::vector<Vec2> finish(Flight& f) override {
    const std::vector<env::Experience> e = stepper_.finish();
    std::vector<Vec2> ends;
    std::int64_t users = 0, served = 0;
    f.packets = 0.0;
    for (int u = 0; u < env_.agents(); ++u) {
      const env::Experience& x = e[static_cast<std::size_t>(u)];
      UabsFlight one;
      one.packets = x.packets();
      one.coverage = x.coverageRatio();
      one.served = ratio(x.served_steps, x.vehicle_steps);
      one.start = x.trajectory.front();
      one.end = env_.agent(u).position;
      one.separation_hovers = x.held_steps;
      f.packets += one.packets;
      served += x.served_steps;
      users = x.vehicle_steps;  // every UABS sees every active GUE
      ends.push_back(one.end);
      f.uabs.push_back(one);
    }
    f.coverage = ratio(served, users);  // the fleet's: each GUE has at most one server
    f.end_position = ends.front();
    return ends;
  }

 private:
  env::FleetEnv env_;
  env::FleetEpisodeStepper stepper_;
};

}  // namespace

std::unique_ptr<WindowFlyer> oneUabsFlyer(const env::TaskParams& p, traffic::TrafficSource& traffic,
                                          const env::StateEncoder& encoder, env::Actor& actor,
                                          const env::EpisodeSeeds& seeds, env::StepObserver* observer) {
  return std::make_unique<OneUabsFlyer>(p, traffic, encoder, actor, seeds, observer);
}

std::unique_ptr<WindowFlyer> fleetFlyer(const env::TaskParams& p, traffic::TrafficSource& traffic,
                                        const env::StateEncoder& encoder, env::FleetActor& actor,
                                        const env::EpisodeSeeds& seeds, env::FleetObserver* observer) {
  return std::make_unique<FleetFlyer>(p, traffic, encoder, actor, seeds, observer);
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
