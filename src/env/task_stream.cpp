#include "uabs/env/task_stream.hpp"

#include "uabs/core/rng.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace uabs::env {

std::uint64_t TaskInstance::trafficSeed(int episode) const {
  return fixed_traffic ? traffic_seed : deriveSeed(traffic_seed, static_cast<std::uint64_t>(episode));
}

ToyTaskStream::ToyTaskStream(ToyConfig toy, TaskParams params, int tasks)
    : toy_(std::move(toy)),
      params_(std::move(params)),
      tasks_(tasks),
      clockwise_(std::make_shared<ScriptedTrafficFactory>(toyVehicles(toy_, params_.area, true), params_.step_s)),
      counter_clockwise_(std::make_shared<ScriptedTrafficFactory>(toyVehicles(toy_, params_.area, false), params_.step_s)) {}

TaskInstance ToyTaskStream::task(int i) const {
  TaskInstance t;
  t.index = i;
  const bool cw = toyClockwise(i);
  t.id = cw ? "toy-clockwise" : "toy-counterclockwise";
  t.params = params_;
  t.traffic = cw ? clockwise_ : counter_clockwise_;
  t.fixed_traffic = true;
  t.traffic_seed = 0;
  t.description = {{"kind", "toy"},
                   {"direction", cw ? "clockwise" : "counterclockwise"},
                   {"G", toy_.start_steps.size()},
                   {"uabs_start", params_.uabs.start}};
  return t;
}

}  // namespace uabs::env
