#pragma once
// Internal to `uabs live`: the deployed policy stepping the live world through one window,
// for one UABS (UabsEnv and EpisodeStepper: the paper's) or a fleet (FleetEnv and
// FleetEpisodeStepper, fleet.size = U > 1). The live loop cuts the window; the flyer steps.

#include <memory>
#include <vector>

#include "live_lines.hpp"
#include "uabs/env/fleet_episode.hpp"
#include "uabs/env/uabs_env.hpp"

namespace uabs::live {

class WindowFlyer {
 public:
  virtual ~WindowFlyer() = default;
  /// One live step (SimulationError from the simulation).
  virtual void step() = 0;
  virtual int steps() const = 0;
  virtual bool done() const = 0;
  /// The window's totals into `f` (packets, coverage, end position and, for a fleet, the
  /// per-UABS columns f.uabs); returns where every UABS ended, UABS 0 first.
  virtual std::vector<Vec2> finish(Flight& f) = 0;
};

/// Whom a window's flyer tells of its steps: one UABS's observer (the step log, the live
/// view) or the fleet's (its live view); null: nobody.
struct FlyerObservers {
  env::StepObserver* one = nullptr;
  env::FleetObserver* fleet = nullptr;
};

/// The deployed method's policy, as the live loop flies it: one UABS at p.uabs.start, or
/// the fleet of p.fleet (UABS 0 at p.uabs.start, the others at p.fleet.starts).
class DeployedPolicy {
 public:
  virtual ~DeployedPolicy() = default;
  virtual std::unique_ptr<WindowFlyer> flyer(const env::TaskParams& p, traffic::TrafficSource& traffic,
                                             const env::StateEncoder& encoder, const env::EpisodeSeeds& seeds,
                                             const FlyerObservers& observers) = 0;
};

std::unique_ptr<DeployedPolicy> deployedPolicy(std::unique_ptr<env::Actor> actor);
std::unique_ptr<DeployedPolicy> deployedPolicy(std::unique_ptr<env::FleetActor> actor);

/// Where the fleet of a live run is when a window begins: UABS 0 at `first`, the others
/// where the resumed stream left them (`resumed`, when it holds U positions in the area),
/// else fleet.starts, else drawn at least fleet.min_separation apart (env::drawOtherStarts)
/// from `seed`. One UABS: {first}.
std::vector<Vec2> fleetPositions(const env::FleetConfig& fleet, const Area& area, const Vec2& first,
                                 const std::vector<Vec2>& resumed, std::uint64_t seed);

}  // namespace uabs::live
