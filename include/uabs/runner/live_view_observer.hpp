#pragma once
/// \file live_view_observer.hpp
/// Drives a traffic source's live view (sumo-gui) from the episode: after reset() and
/// every step, the UABS position, the coverage disc and the covered vehicles.

#include <vector>

#include "uabs/env/experience.hpp"
#include "uabs/env/fleet_episode.hpp"
#include "uabs/traffic/live_view.hpp"

namespace uabs::runner {

/// The horizontal distance at which a GUE is covered with probability 1/2 (the disc the
/// live view draws): 5.1 m for the toy preset, about 230 m for the urban one.
double coverageRadius(const radio::ChannelModel& channel, double altitude_m);

class LiveViewObserver final : public env::StepObserver {
 public:
  void onReset(const env::UabsEnv& env) override;
  void onStep(const env::UabsEnv& env, int t, int action, int reward) override;

 private:
  void show(const env::UabsEnv& env);
  double radius_ = -1.0;
  std::vector<traffic::VehicleId> covered_;
};

/// The same for a fleet: every UABS with its disc, and the users it serves (association)
/// in its colour.
class FleetLiveViewObserver final : public env::FleetObserver {
 public:
  void onReset(const env::FleetEnv& env) override;
  void onStep(const env::FleetEnv& env, int t, std::span<const int> actions) override;

 private:
  void show(const env::FleetEnv& env);
  double radius_ = -1.0;
  std::vector<std::vector<traffic::VehicleId>> served_;
  std::vector<traffic::ViewMark> marks_;
};

}  // namespace uabs::runner
