#include "uabs/traffic/scripted_traffic.hpp"

#include <stdexcept>

#include "uabs/core/error.hpp"

namespace uabs::traffic {

double pathLength(const std::vector<Vec2>& path) {
  double total = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) total += (path[k] - path[k - 1]).norm();
  return total;
}

Vec2 pointAlong(const std::vector<Vec2>& path, double s) {
  if (path.empty()) return Vec2::Zero();
  if (s <= 0.0) return path.front();
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Vec2 seg = path[k] - path[k - 1];
    const double len = seg.norm();
    if (s <= len) return len > 0.0 ? Vec2(path[k - 1] + seg * (s / len)) : path[k - 1];
    s -= len;
  }
  return path.back();
}

ScriptedTraffic::ScriptedTraffic(std::vector<ScriptedVehicle> vehicles, double step_length_s)
    : vehicles_(std::move(vehicles)), step_length_s_(step_length_s) {
  if (!(step_length_s_ > 0.0)) throw Error("scripted traffic: step length must be > 0");
  lengths_.reserve(vehicles_.size());
  for (std::size_t g = 0; g < vehicles_.size(); ++g) {
    const auto& v = vehicles_[g];
    if (v.path.size() < 2) throw Error("scripted traffic: vehicle " + v.name + ": path needs at least two points");
    if (!(v.speed_mps > 0.0)) throw Error("scripted traffic: vehicle " + v.name + ": speed must be > 0");
    if (v.start_step < 0) throw Error("scripted traffic: vehicle " + v.name + ": start step must be >= 0");
    lengths_.push_back(pathLength(v.path));
  }
  frame_.reserve(vehicles_.size());
  reset(0);
}

void ScriptedTraffic::reset(std::uint64_t /*seed*/) {
  t_ = 0;
  fillFrame();
}

void ScriptedTraffic::step() {
  ++t_;
  fillFrame();
}

void ScriptedTraffic::fillFrame() {
  frame_.clear();
  for (std::size_t g = 0; g < vehicles_.size(); ++g) {
    const auto& v = vehicles_[g];
    if (t_ < v.start_step) continue;  // not yet on the road (t < t_g)
    const double s = v.speed_mps * step_length_s_ * static_cast<double>(t_ - v.start_step);
    // Tolerance so that a vehicle exactly at its end point at t = T_g is still shown.
    if (s > lengths_[g] + 1e-9) continue;  // left at the end of its path (t > T_g)
    frame_.push_back({static_cast<VehicleId>(g), pointAlong(v.path, s)});
  }
}

std::string ScriptedTraffic::describe() const { return "scripted: " + std::to_string(vehicles_.size()) + " vehicles"; }

}  // namespace uabs::traffic
