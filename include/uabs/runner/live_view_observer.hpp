#pragma once
/// \file live_view_observer.hpp
/// Drives a traffic source's live view (sumo-gui) from the episode: after reset() and
/// every step, the UABS position, the coverage disc and the covered vehicles.

#include <vector>

#include "uabs/env/experience.hpp"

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

}  // namespace uabs::runner
