#pragma once
// Traffic for the fleet tests: a wrapper that counts step() calls, users that stand
// still, and seeded scripted traffic with many GUEs that enter and leave over a long episode.

#include <string>
#include <utility>
#include <vector>

#include "uabs/core/rng.hpp"
#include "uabs/env/task.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace uabs::fleet_test {

/// Forwards to another source and counts how often the traffic advanced.
class CountingTraffic final : public traffic::TrafficSource {
 public:
  explicit CountingTraffic(traffic::TrafficSource& inner) : inner_(inner) {}
  void reset(std::uint64_t seed) override { inner_.reset(seed); }
  void step() override {
    ++steps;
    inner_.step();
  }
  int time() const override { return inner_.time(); }
  const traffic::VehicleFrame& vehicles() const override { return inner_.vehicles(); }
  const std::string& name(traffic::VehicleId id) const override { return inner_.name(id); }
  double stepLength() const override { return inner_.stepLength(); }
  bool deterministic() const override { return inner_.deterministic(); }
  std::string describe() const override { return "counting: " + inner_.describe(); }

  int steps = 0;

 private:
  traffic::TrafficSource& inner_;
};

/// Users that stand still: the same frame at every step.
class StillTraffic final : public traffic::TrafficSource {
 public:
  explicit StillTraffic(traffic::VehicleFrame frame) : frame_(std::move(frame)) {}
  void reset(std::uint64_t) override {}
  void step() override {}
  int time() const override { return 0; }
  const traffic::VehicleFrame& vehicles() const override { return frame_; }
  const std::string& name(traffic::VehicleId) const override { return name_; }
  std::string describe() const override { return "still"; }

 private:
  traffic::VehicleFrame frame_;
  std::string name_ = "still";
};

/// A 600 m x 400 m area, urban radio at 100 m (soft coverage, LoS draws matter), small
/// C_max and p_msg < 1 so that both packet draws and the C_max picks happen.
inline env::TaskParams fleetParams(int horizon) {
  env::TaskParams p;
  p.area = {0.0, 0.0, 600.0, 400.0};
  p.horizon_steps = horizon;
  p.c_max = 3;
  p.p_msg = 0.6;
  p.uabs.start = {300.0, 200.0};
  p.uabs.altitude_m = 100.0;
  p.uabs.speed_mps = 20.0;
  return p;
}

/// `n` GUEs on random three-point paths through the area at 5-15 m/s, starting at steps
/// 1..`last_start` (so the frame grows and shrinks over the episode).
inline std::vector<traffic::ScriptedVehicle> randomGues(std::uint64_t seed, int n, const Area& a, int last_start) {
  Rng rng(seed);
  auto point = [&] { return Vec2(rng.uniform(a.x_min, a.x_max), rng.uniform(a.y_min, a.y_max)); };
  std::vector<traffic::ScriptedVehicle> out;
  for (int g = 0; g < n; ++g) {
    const Vec2 p0 = point(), p1 = point(), p2 = point();
    const double speed = rng.uniform(5.0, 15.0);
    const int start = static_cast<int>(rng.uniformInt(1, last_start));
    out.push_back({"gue" + std::to_string(g), {p0, p1, p2}, speed, start});
  }
  return out;
}

}  // namespace uabs::fleet_test
