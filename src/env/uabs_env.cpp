#include "uabs/env/uabs_env.hpp"

#include <string>

#include "uabs/core/error.hpp"

namespace uabs::env {

namespace {
const TaskParams& oneUabs(const TaskParams& params) {
  if (params.fleet.size != 1)
    throw Error("fleet.size = " + std::to_string(params.fleet.size) +
                ": the one-UABS environment flies one UABS; a fleet flies in env::FleetEnv");
  return params;
}
}  // namespace

UabsEnv::UabsEnv(const TaskParams& params, traffic::TrafficSource& traffic) : fleet_(oneUabs(params), traffic) {}

int UabsEnv::step(int action) {
  fleet_.step(std::span<const int>(&action, 1));
  return fleet_.reward(0);
}

}  // namespace uabs::env
