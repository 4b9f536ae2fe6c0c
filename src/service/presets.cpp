#include "uabs/service/presets.hpp"

#include "uabs/core/error.hpp"

namespace uabs::service {

namespace {

// Section IV-A with Table I's toy column, on [-20, 20] x [0, 40] so that p_u[0] = [20, 0]
// is the bottom-right corner (docs/model.md). Radio: Table I's SNR_th = 50 dB is unreachable
// (docs/model.md); with P_tx = 0 dBm, noise -100 dBm, f_c = 30 GHz and the UABS 10 m up,
// SNR_th = 16 dB gives an LoS coverage radius of 5.1 m.
constexpr const char* kToy = R"json({
  "name": "toy",
  "scenario": {"kind": "toy", "toy": {"vehicle_speed_mps": 1, "start_steps": [1, 2, 3]}},
  "task": {
    "area": {"x_min": -20, "y_min": 0, "x_max": 20, "y_max": 40},
    "horizon_steps": 60, "step_s": 1, "c_max": 10, "p_msg": 1,
    "uabs": {"start": [20, 0], "altitude_m": 10, "speed_mps": 1, "diagonal": "unit_speed"},
    "radio": {"environment": "urban", "los_mode": "draw", "carrier_ghz": 30, "tx_power_dbm": 0,
              "tx_gain_db": 0, "rx_gain_db": 0, "noise_dbm": -100, "snr_threshold_db": 16}
  },
  "encoder": {"kind": "occupancy_grid", "cells_x": 8, "cells_y": 8, "uabs_position": true},
  "policy": {"hidden": [64, 64]},
  "reinforce": {"learning_rate": 0.001, "discount": 0.8},
  "comps": {"meta_learning_rate": 0.0001},
  "experiment": {"tasks": 50, "episodes": 50}
})json";

}  // namespace

std::vector<std::string> presetNames() { return {"toy"}; }

bool isPreset(const std::string& name) {
  for (const auto& n : presetNames())
    if (n == name) return true;
  return false;
}

config::Json presetJson(const std::string& name) {
  if (name == "toy") return config::Json::parse(kToy);
  throw ConfigError("", "preset", "unknown preset \"" + name + "\"");
}

}  // namespace uabs::service
