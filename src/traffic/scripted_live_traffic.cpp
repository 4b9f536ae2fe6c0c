// ScriptedLiveTraffic: scripted traffic as one continuous live stream (live_traffic.hpp).
#include <cmath>

#include "uabs/core/error.hpp"
#include "uabs/traffic/live_traffic.hpp"

namespace uabs::traffic {

ScriptedLiveTraffic::ScriptedLiveTraffic(ScriptedLiveConfig config)
    : c_(std::move(config)), pattern_(c_.vehicles, c_.step_length_s) {
  if (!(c_.warmup_s >= 0.0)) throw Error("scripted live traffic: warm-up must be >= 0");
  warmup_steps_ = static_cast<int>(std::llround(c_.warmup_s / c_.step_length_s));
}

void ScriptedLiveTraffic::reset(std::uint64_t seed) {
  pattern_.reset(seed);
  steps_ = 0;
  t_ = 0;
  closed_ = false;
  for (int k = 0; k < warmup_steps_; ++k) step();
  t_ = 0;
}

void ScriptedLiveTraffic::step() {
  if (closed_) throw SimulationError("scripted live traffic: step() after close()");
  if (c_.fail_at && steps_ + 1 == *c_.fail_at) {
    c_.fail_at.reset();  // fails once, as a simulation that dies
    throw SimulationError("scripted live traffic: the simulation failed at step " + std::to_string(steps_ + 1));
  }
  ++steps_;
  ++t_;
  if (c_.reload_at && steps_ == *c_.reload_at) {
    pattern_.reset(0);  // the clock goes back to the pattern's start
    ++reloads_;
  } else {
    pattern_.step();
  }
  if (c_.after_step) c_.after_step(steps_);
}

double ScriptedLiveTraffic::simulationTime() const {
  return c_.begin_s + c_.step_length_s * static_cast<double>(pattern_.time());
}

int ScriptedLiveTraffic::expectedVehicles() const {
  int waiting = 0;  // not yet departed: t < t_g
  for (const auto& v : c_.vehicles)
    if (pattern_.time() < v.start_step) ++waiting;
  return waiting + static_cast<int>(pattern_.vehicles().size());
}

LiveFacts ScriptedLiveTraffic::facts() const {
  LiveFacts f;
  f.trace_key = "live: scripted";
  f.seed = c_.seed;
  f.warmup_s = c_.warmup_s;
  f.backend = "scripted";
  return f;
}

std::string ScriptedLiveTraffic::describe() const {
  return "scripted live: " + std::to_string(c_.vehicles.size()) + " vehicles";
}

std::vector<ScriptedVehicle> scriptedCrowd(const std::string& prefix, int count, const Area& area, int from_step,
                                           int to_step, double step_length_s) {
  if (count < 0 || to_step <= from_step) throw Error("scriptedCrowd: needs count >= 0 and to_step > from_step");
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
  std::vector<ScriptedVehicle> out;
  for (int k = 0; k < count; ++k) {
    const double x = area.x_min + area.width() * (0.5 + k % side) / side;
    const double y = area.y_min + area.height() * (0.5 + k / side) / side;
    ScriptedVehicle v;
    v.name = prefix + std::to_string(k);
    v.path = {Vec2(x, y), Vec2(x + 1.0, y)};
    v.speed_mps = 1.0 / (step_length_s * static_cast<double>(to_step - from_step));  // 1 m from t_g to T_g = to_step
    v.start_step = from_step;
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace uabs::traffic
