#pragma once
/// \file traffic_source.hpp
/// The traffic interface: whatever moves the ground vehicles (GUEs) - a scripted pattern,
/// embedded SUMO, SUMO over TraCI, a recorded trace - yields, at each time step, the
/// positions of the vehicles that are on the road. The radio and the UABS task see only
/// this interface.
///
/// Time is discrete: t = 0, 1, ..., one step of `stepLength()` seconds each (1 s in the
/// paper). `reset()` puts the source at t = 0; `step()` advances it by one step.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "uabs/core/geometry.hpp"

namespace uabs::traffic {

class LiveView;  // live_view.hpp

/// Index of a vehicle in its source's name table (stable for the lifetime of the source).
using VehicleId = std::uint32_t;

/// One active ground vehicle at the current time step.
struct GroundVehicle {
  VehicleId id = 0;
  Vec2 position = Vec2::Zero();  ///< metres, in the frame of the operating area
};

/// The active ground vehicles at one time step, p[t] = [p_1[t], ..., p_G[t]] restricted
/// to the vehicles that are on their path at t (t_g <= t <= T_g).
using VehicleFrame = std::vector<GroundVehicle>;

class TrafficSource {
 public:
  virtual ~TrafficSource() = default;

  /// Starts an episode: time 0, vehicles as at the start of the traffic pattern. `seed`
  /// drives any randomness of the traffic model (SUMO's --seed); a deterministic source
  /// ignores it.
  virtual void reset(std::uint64_t seed) = 0;

  /// Advances by one time step: p[t+1] ~ P_tau(p[t+1] | p[t]).
  virtual void step() = 0;

  /// The current time step index t.
  virtual int time() const = 0;

  /// The active ground vehicles at the current time step.
  virtual const VehicleFrame& vehicles() const = 0;

  /// The name of a vehicle (SUMO's vehicle id, or "gue<k>" for scripted traffic).
  virtual const std::string& name(VehicleId id) const = 0;

  /// Seconds per step (1 s in the paper).
  virtual double stepLength() const { return 1.0; }

  /// True if reset(seed) gives the same traffic for every seed.
  virtual bool deterministic() const { return false; }

  /// One-line description for logs ("scripted: 3 vehicles", "libsumo: run.sumocfg", ...).
  virtual std::string describe() const = 0;

  /// The live view (sumo-gui) of this source, or nullptr when it has none. In GUI mode the
  /// env calls liveView()->show(...) after reset() and after every step() (live_view.hpp).
  virtual LiveView* liveView() { return nullptr; }
};

}  // namespace uabs::traffic
