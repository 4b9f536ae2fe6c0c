#pragma once
/// \file scripted_traffic.hpp
/// The paper's traffic pattern without a traffic simulator (Section II-A): vehicle g
/// follows the piecewise-linear path P_g at constant speed v_g from its start time t_g,
/// and leaves when it reaches the end of its path (T_g). Deterministic; used by the toy
/// example and by unit tests.

#include <vector>

#include "uabs/traffic/traffic_factory.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::traffic {

/// tau_g = (P_g, v_g, t_g) for one ground vehicle.
struct ScriptedVehicle {
  std::string name;
  std::vector<Vec2> path;  ///< P_g: successive points, at least two
  double speed_mps = 1.0;  ///< v_g
  int start_step = 1;      ///< t_g in {1, ..., T}
};

/// Position at arc length s along a polyline (s is clamped to [0, length]).
Vec2 pointAlong(const std::vector<Vec2>& path, double s);

/// Total length of a polyline.
double pathLength(const std::vector<Vec2>& path);

class ScriptedTraffic final : public TrafficSource {
 public:
  explicit ScriptedTraffic(std::vector<ScriptedVehicle> vehicles, double step_length_s = 1.0);

  void reset(std::uint64_t seed) override;
  void step() override;
  int time() const override { return t_; }
  const VehicleFrame& vehicles() const override { return frame_; }
  const std::string& name(VehicleId id) const override { return vehicles_.at(id).name; }
  double stepLength() const override { return step_length_s_; }
  bool deterministic() const override { return true; }
  std::string describe() const override;

  const std::vector<ScriptedVehicle>& pattern() const noexcept { return vehicles_; }

 private:
  void fillFrame();

  std::vector<ScriptedVehicle> vehicles_;
  std::vector<double> lengths_;
  double step_length_s_;
  int t_ = 0;
  VehicleFrame frame_;
};

/// Scripted traffic as a factory (the toy, a scripted task file): every make() is a new
/// ScriptedTraffic over the same pattern.
class ScriptedTrafficFactory final : public TrafficFactory {
 public:
  explicit ScriptedTrafficFactory(std::vector<ScriptedVehicle> vehicles, double step_length_s = 1.0)
      : vehicles_(std::move(vehicles)), step_length_s_(step_length_s) {}
  std::unique_ptr<TrafficSource> make() const override {
    return std::make_unique<ScriptedTraffic>(vehicles_, step_length_s_);
  }

 private:
  std::vector<ScriptedVehicle> vehicles_;
  double step_length_s_;
};

}  // namespace uabs::traffic
