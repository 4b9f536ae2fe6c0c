#include "uabs/runner/presets.hpp"

#include "uabs/core/error.hpp"
#include "uabs/runner/experiment_config.hpp"

namespace uabs::runner {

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
  "encoder": {"kind": "relative_grid", "cells_x": 9, "cells_y": 9, "uabs_position": true},
  "policy": {"hidden": [64, 64]},
  "reinforce": {"learning_rate": 0.001, "discount": 0.8, "returns": "raw"},
  "comps": {"meta_learning_rate": 0.0001},
  "experiment": {"tasks": 50, "episodes": 50}
})json";

// Section IV-B with Table I's urban column on the scenario that ships with uabs
// (sumo_scenarios/default: an urban grid of 1513 m x 917 m with background traffic): K = 50
// synthetic tasks with G in [15, 30] ground users between random edges, v_g around
// 10 m/s, random UABS start in a 1500 m x 900 m area; UABS at 100 m. REINFORCE weights
// eq. (8) with standardised returns: with raw returns (up to 50 per step over 300 steps)
// eta = 0.001 makes the policy deterministic after one episode (docs/model.md).
constexpr const char* kUrban = R"json({
  "name": "urban",
  "scenario": {"kind": "sumo", "sumo": {
    "traffic": {"sumo": {"sumocfg": "sumo_scenarios/default/default.sumocfg", "warmup_s": 300},
                "mode": "replay", "seed_policy": "fixed", "sumo_seed": 42},
    "ground_users": "synthetic",
    "demand": {"g_min": 15, "g_max": 30, "speed_mean_mps": 10, "speed_std_mps": 1,
               "depart_min_step": 1, "depart_max_step": 60, "p_msg_min": 1, "p_msg_max": 1},
    "area_size": [1500, 900], "seed": 2023}},
  "task": {
    "horizon_steps": 300, "step_s": 1, "c_max": 10, "p_msg": 1,
    "uabs": {"altitude_m": 100, "speed_mps": 20, "diagonal": "unit_speed"},
    "radio": {"environment": "urban", "los_mode": "draw", "carrier_ghz": 30, "tx_power_dbm": 20,
              "tx_gain_db": 0, "rx_gain_db": 0, "noise_dbm": -100, "snr_threshold_db": -10}
  },
  "encoder": {"kind": "relative_grid", "cells_x": 12, "cells_y": 8, "uabs_position": true},
  "policy": {"hidden": [64, 64]},
  "reinforce": {"learning_rate": 0.001, "discount": 0.8, "returns": "normalized"},
  "comps": {"meta_learning_rate": 0.0001},
  "experiment": {"tasks": 50, "episodes": 50},
  "log": {"trajectories": "first_last"}
})json";

}  // namespace

std::vector<std::string> presetNames() { return {"toy", "urban", "urban-bologna", "urban-bologna-fleet", "urban-conflicting", "urban-paper"};
}

bool isPreset(const std::string& name) {
  for (const auto& n : presetNames())
    if (n == name) return true;
  return false;
}

config::Json presetJson(const std::string& name) {
  if (name == "toy") return config::Json::parse(kToy);
  if (name == "urban") return config::Json::parse(kUrban);
  if (name == "urban-bologna") {
    // The same on the real Bologna "joined" scenario (Andrea Costa + Pasubio, real demand
    // as background), as the paper: a 1500 m x 900 m area in the middle of the net.
    // Needs ../shared/scenarios (next to the source tree) or tools/fetch_bologna.sh.
    config::Json j = config::Json::parse(kUrban);
    j["name"] = "urban-bologna";
    j["scenario"]["sumo"]["traffic"]["sumo"]["sumocfg"] = "../shared/scenarios/bologna/joined/run.sumocfg";
    return j;
  }
  if (name == "urban-bologna-fleet") {
    // A fleet of U = 4 UABS over urban-bologna (issue 21, docs/model.md "Fleet"): at the
    // morning peak one UABS is capped at C_max for most of the area's users. Starts at
    // least 100 m apart on the ground (two cells at 100 m altitude closer than that serve
    // nearly the same users), orthogonal bands, best-SNR association, a learner per UABS;
    // the methods are those with a fleet form.
    config::Json j = presetJson("urban-bologna");
    j["name"] = "urban-bologna-fleet";
    j["fleet"] = {{"size", 4}, {"min_separation", 100.0}, {"learning", "independent"}};
    j["experiment"]["methods"] = {"comps", "transfer", "conventional", "hover", "greedy", "centroid"};
    return j;
  }
  if (name == "urban-conflicting") {
    // Urban tasks that conflict by construction, the urban analogue of the toy
    // (docs/model.md): every ground user drives one corridor across the area, from A to B
    // on even tasks and from B to A on odd tasks. Everything else is `urban`.
    config::Json j = config::Json::parse(kUrban);
    j["name"] = "urban-conflicting";
    j["scenario"]["sumo"]["demand"]["corridors"] = 1;
    j["scenario"]["sumo"]["demand"]["corridor_min_length_m"] = 1000;
    return j;
  }
  if (name == "urban-paper") {
    // The paper's own choices and nothing else, for the comparison of docs/results.md:
    // Table I's eta = 1e-3 and kappa = 1e-4, eq. (8)'s raw returns and Section II-A's state
    // (the UABS and GUE positions). Everything else (scenario, radio, network, I_meta, B)
    // is `urban`, where the paper gives no value.
    config::Json j = config::Json::parse(kUrban);
    j["name"] = "urban-paper";
    j["reinforce"] = {{"learning_rate", 0.001}, {"discount", 0.8}, {"returns", "raw"}};
    j["comps"] = {{"meta_learning_rate", 0.0001}};
    j["encoder"] = {{"kind", "positions"}};
    return j;
  }
  throw ConfigError("", "preset", "unknown preset \"" + name + "\"");
}

config::Json presetFileJson(const std::string& name) {
  // Not resolvedJson(): the radio's derived constants are left as the preset has them.
  return config::toJson(loadExperimentConfig(name, {}));
}

}  // namespace uabs::runner
