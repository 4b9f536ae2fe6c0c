#pragma once
/// \file live_traffic.hpp
/// A live simulation source: the one continuous simulation `uabs live` flies over
/// (docs/live.md). A TrafficSource plus what the live loop reads from the simulation: its
/// clock, its end, the vehicles it still expects, reloads by other clients, the net's area,
/// and the facts its logs name (seed, warm-up, arguments, server). `SumoTraffic`
/// (sumo_traffic.hpp) is the real one; `ScriptedLiveTraffic` below runs the same loop on
/// scripted traffic (tests: window cuts, resume and lag without SUMO).
///
/// The live loop resets the source once, then only steps it: the recorder
/// (window_recorder.hpp) sees it one window at a time.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "uabs/traffic/scripted_traffic.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::traffic {

/// What the logs say about the simulation that really ran (SUMO: `run.jsonl`'s "sumo").
struct LiveFacts {
  std::string trace_key;               ///< the key of the windows' traces
  std::uint32_t seed = 0;              ///< SUMO's --seed (connect: the server's)
  double warmup_s = 0.0;               ///< simulated before t = 0
  std::vector<std::string> arguments;  ///< the simulator's arguments (empty when none or joined)
  int port = 0;                        ///< TraCI port; 0 = none
  int server_pid = 0;                  ///< a launched server's process id; 0 = none
  std::string backend;                 ///< how positions are read: embedded, traci or scripted
};

class LiveTraffic : public TrafficSource {
 public:
  /// The simulation's clock at the current step [s].
  virtual double simulationTime() const = 0;
  /// The simulation's end time [s] (SUMO's --end), or none. May ask the simulation.
  virtual std::optional<double> endTime() = 0;
  /// Vehicles still expected (running or waiting to depart); 0: the demand is exhausted.
  virtual int expectedVehicles() const = 0;
  /// Times the clock went back during this source's life (another client reloaded).
  virtual int reloads() const = 0;
  /// The net's area (known after reset()).
  virtual Area area() const = 0;
  /// Ends this client's part in the simulation (a later reset() starts again).
  virtual void close() = 0;
  virtual LiveFacts facts() const = 0;
};

/// A scripted stream for the live loop. Steps count from reset(): the warm-up steps
/// first, then t = 0, 1, ... as the loop steps it.
struct ScriptedLiveConfig {
  std::vector<ScriptedVehicle> vehicles;  ///< the pattern (ScriptedTraffic), in pattern steps
  double step_length_s = 1.0;
  Area area{0.0, 0.0, 100.0, 100.0};      ///< the net
  double begin_s = 0.0;                   ///< the clock at pattern step 0
  double warmup_s = 0.0;                  ///< stepped by reset() (the launch mode's fast-forward)
  std::optional<double> end_s;            ///< the simulation's end time; none = only the vehicles end it
  std::optional<int> reload_at;           ///< the step (from reset) after which the pattern restarts at step 0
  std::optional<int> fail_at;             ///< the step (from reset) that throws SimulationError
  std::uint32_t seed = 0;                 ///< reported as the simulation's seed
  std::function<void(int step)> after_step;  ///< called after each step (from reset) with its number
};

class ScriptedLiveTraffic final : public LiveTraffic {
 public:
  explicit ScriptedLiveTraffic(ScriptedLiveConfig config);

  void reset(std::uint64_t seed) override;
  void step() override;
  int time() const override { return t_; }
  const VehicleFrame& vehicles() const override { return pattern_.vehicles(); }
  const std::string& name(VehicleId id) const override { return pattern_.name(id); }
  double stepLength() const override { return c_.step_length_s; }
  bool deterministic() const override { return true; }
  std::string describe() const override;

  double simulationTime() const override;
  std::optional<double> endTime() override { return c_.end_s; }
  int expectedVehicles() const override;
  int reloads() const override { return reloads_; }
  Area area() const override { return c_.area; }
  void close() override { closed_ = true; }
  LiveFacts facts() const override;

  bool closed() const noexcept { return closed_; }
  int stepsSinceReset() const noexcept { return steps_; }

 private:
  ScriptedLiveConfig c_;
  ScriptedTraffic pattern_;
  int warmup_steps_ = 0;
  int steps_ = 0;  ///< step() calls since reset, warm-up included
  int t_ = 0;
  int reloads_ = 0;
  bool closed_ = false;
};

/// `count` vehicles spread over `area` (a grid), each on the road from pattern step
/// `from_step` to `to_step` (both included), creeping 1 m east meanwhile: a crowd that
/// arrives and leaves at once.
std::vector<ScriptedVehicle> scriptedCrowd(const std::string& prefix, int count, const Area& area, int from_step,
                                           int to_step, double step_length_s = 1.0);

}  // namespace uabs::traffic
