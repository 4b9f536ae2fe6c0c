#pragma once
/// \file live_config.hpp
/// The `live` section of a configuration: how `uabs live` cuts one continuous SUMO
/// simulation into windows that become tasks, who flies, who learns and what is logged
/// (docs/live.md gives every choice and its reason).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "uabs/core/config_fields.hpp"

namespace uabs::runner {

/// Which policy the learner hands to the live UABS after window i.
enum class Handover {
  Adapted,         ///< theta*_i: the policy adapted on window i (traffic changes slowly)
  Initialisation,  ///< theta_{i+1}^0: the next initialisation (CoMPS: the meta-learned one)
};

struct LiveConfig {
  int window_steps = 300;                 ///< T: steps per window (= per task)
  int episodes = 0;                       ///< N per window; 0 = experiment.episodes
  std::string deployed = "comps";         ///< the method whose policy flies
  std::vector<std::string> shadows{"transfer", "conventional", "greedy", "hover", "random", "centroid"};
  Handover handover = Handover::Adapted;
  bool argmax = false;                    ///< fly argmax pi_theta instead of sampling it
  double penetration_rate = 0.1;          ///< scenario vehicles that are ground users
  std::optional<std::array<double, 2>> area_size{{1500.0, 900.0}};  ///< [w, h] centred in the net; null = the net
  double warmup_s = 300.0;                ///< simulated before window 0 (launch mode)
  std::optional<std::uint32_t> sumo_seed;  ///< launch: SUMO --seed; null = derived from the run seed
  double abrupt_factor = 2.0;             ///< a new window starts early when G jumps by this factor
  int abrupt_min_users = 5;               ///< ... and the larger of the two counts is at least this
  int min_window_steps = 60;              ///< no window is shorter (except the last)
  int max_backlog = 2;                    ///< windows waiting for the learner; beyond, the oldest is skipped
  int windows = 0;                        ///< stop after this many windows; 0 = until the simulation ends
  bool keep_traces = false;               ///< keep every window's trace (else only until it is learned)
  bool synchronous = false;               ///< the loop waits for the learner's handover after each window
  double learner_delay_s = 0.0;           ///< test knob: the learner sleeps this long per window

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("window_steps", window_steps, between(2, 1e7), "T: steps of a window; every window becomes a task");
    v("episodes", episodes, between(0, 1e6), "N: episodes the learners adapt on each window; 0 = experiment.episodes");
    v("deployed", deployed, any(), "the method whose policy flies the live UABS");
    v("shadows", shadows, any(), "methods run beside it on the same windows (their live packets are replays)");
    v("handover", handover, any(),
      "policy flown after window i: adapted (theta*_i) or initialisation (theta_{i+1}^0, CoMPS's meta-learned one)");
    v("argmax", argmax, any(), "fly the most likely action instead of sampling the policy");
    v("penetration_rate", penetration_rate, probability(), "fraction of the scenario's vehicles that are ground users");
    v("area_size", area_size, positive(), "[w, h] of the operating area centred in the net; null = the whole net");
    v("warmup_s", warmup_s, between(0.0, 1e7), "seconds simulated before window 0 (launch mode; connect: none)");
    v("sumo_seed", sumo_seed, between(0, 2147483646), "launch: SUMO --seed; null = derived from the run seed");
    v("abrupt_factor", abrupt_factor, between(1.0, 1e6),
      "start a new window early when the ground users in the area over the last 30 steps are this factor above (or "
      "below) those of the window's earlier steps");
    v("abrupt_min_users", abrupt_min_users, between(0, 1e9), "... and the larger of the two means is at least this");
    v("min_window_steps", min_window_steps, between(1, 1e7), "shortest window an abrupt change may cut");
    v("max_backlog", max_backlog, between(0, 1e6),
      "windows queued for the learner; when a new one would exceed it, the oldest queued is skipped (logged)");
    v("windows", windows, between(0, 1e9), "stop after this many windows in this run; 0 = when the simulation ends");
    v("keep_traces", keep_traces, any(), "keep every window's trace in <state>/windows (else deleted once learned)");
    v("synchronous", synchronous, any(),
      "wait at the end of each window until the learner has handed over its policy (reproducible runs; the "
      "simulation waits meanwhile, and so do the other TraCI clients)");
    v("learner_delay_s", learner_delay_s, between(0.0, 1e6), "testing: extra seconds the learner takes per window");
  }
  template <class R>
  void validate(const R& r) const {
    if (min_window_steps > window_steps) r.failField("min_window_steps", "must be <= window_steps");
  }
};

}  // namespace uabs::runner

template <>
struct uabs::config::EnumNames<uabs::runner::Handover> {
  static constexpr std::array<std::pair<uabs::runner::Handover, const char*>, 2> values{{
      {uabs::runner::Handover::Adapted, "adapted"},
      {uabs::runner::Handover::Initialisation, "initialisation"},
  }};
};
