#pragma once
/// \file experiment_config.hpp
/// The whole configuration of a run: scenario (task stream), task parameters (Table I),
/// state encoder, policy network, REINFORCE, CoMPS, the experiment grid (K tasks x N
/// episodes x seeds x methods) and logging. Written back, fully resolved, as the run
/// folder's config.json, from which the run can be repeated exactly.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/env/state_encoder.hpp"
#include "uabs/env/task.hpp"
#include "uabs/learn/comps.hpp"
#include "uabs/learn/fleet_learner.hpp"
#include "uabs/learn/method_registry.hpp"
#include "uabs/learn/reinforce.hpp"
#include "uabs/policy/mlp.hpp"
#include "uabs/runner/live_config.hpp"
#include "uabs/tasks/scenario.hpp"

namespace uabs::runner {

/// K tasks x N episodes x seeds x methods.
struct GridConfig {
  int tasks = 50;      ///< K
  int episodes = 50;   ///< N
  std::vector<std::uint64_t> seeds{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  std::vector<std::string> methods{"conventional", "transfer", "comps", "hover", "random", "greedy"};
  int workers = 0;     ///< parallel (seed, method) pairs; 0 = number of cores
  std::string baseline = "comps";  ///< the summary compares every other method with this one

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("tasks", tasks, between(1, 1000000), "K (Table I): tasks in the stream");
    v("episodes", episodes, between(1, 1000000), "N (Table I): episodes per task");
    v("seeds", seeds, any(), "experiment seeds (policy init, actions, packets, LoS draws)");
    v("methods", methods, any(), "methods to compare (registered: learn/methods.def; `uabs config --methods`)");
    v("workers", workers, between(0, 1024), "(seed, method) pairs run in parallel; 0 = all cores");
    v("baseline", baseline, any(),
      "the method the summary compares every other method with, paired by seed (<baseline>_vs_<method>); a "
      "registered method");
  }
  template <class R>
  void validate(const R& r) const {
    if (seeds.empty()) r.failField("seeds", "needs at least one seed");
    if (methods.empty()) r.failField("methods", "needs at least one method");
    for (std::size_t k = 0; k < methods.size(); ++k)
      if (!learn::findMethod(methods[k]))
        r.failField("methods[" + std::to_string(k) + "]",
                    "unknown method \"" + methods[k] + "\" (one of: " + learn::methodNames() + ")");
    if (!learn::findMethod(baseline))
      r.failField("baseline", "unknown method \"" + baseline + "\" (one of: " + learn::methodNames() + ")");
    // Each (seed, method) pair has one folder and one pair index (experiment_pairs.hpp).
    for (std::size_t i = 0; i < seeds.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (seeds[i] == seeds[j]) r.failField("seeds", "seed " + std::to_string(seeds[i]) + " is listed twice");
    for (std::size_t i = 0; i < methods.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (methods[i] == methods[j]) r.failField("methods", "method " + methods[i] + " is listed twice");
  }
};

/// The held-out evaluation (experiment/heldout.hpp): off unless tasks > 0.
struct HeldoutConfig {
  int tasks = 0;                         ///< M held-out tasks; 0 = off
  std::vector<int> after{0, 10, 25, 49};  ///< stream positions i: after the learner finished task i
  std::vector<int> episodes{0, 1, 5, 10};  ///< n: REINFORCE episodes on a held-out task before it is scored
  std::uint64_t seed = 0x4E1D;           ///< SUMO: the held-out stream's seed (must differ from the stream's)

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("tasks", tasks, between(0, 100000),
      "M held-out tasks from the stream's distribution, never in the stream; 0 = no held-out evaluation");
    v("after", after, any(), "stream positions i after which every learner's next initialisation is evaluated");
    v("episodes", episodes, any(),
      "n: REINFORCE episodes from that initialisation on each held-out task before one scored episode (0 = none)");
    v("seed", seed, any(), "seed of the held-out SUMO task stream (scenario.sumo.seed is the stream's); toy: unused");
  }
  template <class R>
  void validate(const R& r) const {
    if (tasks == 0) return;
    if (after.empty()) r.failField("after", "needs at least one stream position");
    if (episodes.empty()) r.failField("episodes", "needs at least one n");
    for (std::size_t k = 0; k < after.size(); ++k)
      if (after[k] < 0 || (k > 0 && after[k] <= after[k - 1]))
        r.failField("after", "stream positions must be >= 0 and increasing");
    for (std::size_t k = 0; k < episodes.size(); ++k)
      if (episodes[k] < 0 || (k > 0 && episodes[k] <= episodes[k - 1]))
        r.failField("episodes", "n values must be >= 0 and increasing");
  }
};

enum class TrajectoryLog { All, FirstLast, None };

struct LogConfig {
  bool steps = false;                       ///< one JSON line per step (--log-steps)
  TrajectoryLog trajectories = TrajectoryLog::All;
  bool initial_rollout = true;              ///< argmax trajectory of theta_i^0 per task
  bool keep_experience = false;             ///< keep CoMPS's experience store after a pair finishes
  bool save_initialisations = true;         ///< theta_i^0 of every task as init/task_<i>.vec

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("steps", steps, any(), "write steps.jsonl: one line per step with per-vehicle link details");
    v("trajectories", trajectories, any(), "UABS trajectory in episodes.jsonl: all, first_last (episodes 0 and N-1), none");
    v("initial_rollout", initial_rollout, any(), "record the argmax trajectory of theta_i^0 in tasks.jsonl");
    v("keep_experience", keep_experience, any(), "keep CoMPS's experience store when a pair is done");
    v("save_initialisations", save_initialisations, any(), "save theta_i^0 of every task (init/task_<i>.vec)");
  }
};

/// The `fleet` section: the fleet model (env::FleetConfig: size, separation, starts, C_max,
/// association, channel) and how its UABS learn (learn::FleetLearning), in one section.
struct FleetSettings : env::FleetConfig {
  learn::FleetLearning learning = learn::FleetLearning::Independent;

  template <class V>
  void fields(V& v) {
    env::FleetConfig::fields(v);
    v("learning", learning, config::any(),
      "how the UABS learn (fleet.size > 1): independent (a learner and initialisation each), pooled (one learner, "
      "one experience store, one initialisation for all), federated (a store each, initialisations averaged at "
      "task boundaries)");
  }
  template <class R>
  void validate(const R& r) const {
    env::FleetConfig::validate(r);
  }
};

struct ExperimentConfig {
  std::string name = "toy";
  tasks::ScenarioConfig scenario;
  env::TaskParams task;
  FleetSettings fleet;
  env::EncoderConfig encoder;
  policy::MlpConfig policy;
  learn::ReinforceConfig reinforce;
  learn::CompsConfig comps;
  GridConfig experiment;
  HeldoutConfig heldout;
  LiveConfig live;
  LogConfig log;

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("name", name, any(), "name of the run");
    v("scenario", scenario, any(), "where the tasks come from");
    v("task", task, any(), "task parameters shared by every task (Table I)");
    v("fleet", fleet, any(), "the fleet of U UABS over the one traffic (docs/model.md, \"Fleet\"; size 1: the paper)");
    v("encoder", encoder, any(), "state encoder (docs/model.md)");
    v("policy", policy, any(), "policy network");
    v("reinforce", reinforce, any(), "conventional RL, eqs. (8)-(9)");
    v("comps", comps, any(), "CoMPS, eqs. (13)-(15)");
    v("experiment", experiment, any(), "the experiment grid");
    v("heldout", heldout, any(), "held-out few-shot evaluation of the learners' initialisations (off by default)");
    v("live", live, any(), "uabs live: windows of one continuous simulation as tasks (docs/live.md)");
    v("log", log, any(), "what the run folder records");
  }
};

/// The command that runs a configuration: the few settings every command reads but whose
/// key differs by command have one reader each below (docs/architecture.md, "Where each
/// setting lives").
enum class Command { Experiment, Serve, Live };

/// N, the episodes per task: experiment.episodes (`uabs serve -N` and `uabs experiment -N`
/// set it); `uabs live`: live.episodes when > 0, else experiment.episodes.
int episodesPerTask(const ExperimentConfig& config, Command command);

/// The task parameters every task of a command starts from (a task kind may override
/// some: a task file's "task" object, a stream's area and p_u[0]): task.*, with T, the
/// steps per episode, task.horizon_steps; `uabs live`: live.window_steps, the longest
/// window (a window cut early is a task of its trace's steps); and the fleet, fleet.*.
env::TaskParams taskParams(const ExperimentConfig& config, Command command);

/// The penetration rate of the scenario's own vehicles (the fraction that are ground users):
/// `uabs live`: live.penetration_rate; otherwise scenario.sumo.traffic.penetration_rate
/// (null: SUMO's rule, 1 without added demand, 0 with it; a SUMO task file may set its own).
std::optional<double> penetrationRate(const ExperimentConfig& config, Command command);

/// Reads a configuration: `source` is a preset name (toy, urban, ...) or a JSON file.
/// A file may start from a preset with "preset": "<name>" and override any key.
/// `overrides` are "dotted.key=value" settings applied last (value parsed as JSON, else
/// taken as a string), e.g. "reinforce.learning_rate=0.01".
ExperimentConfig loadExperimentConfig(const std::string& source, const std::vector<std::string>& overrides = {});

/// The fully resolved configuration as JSON (radio constants filled in).
config::Json resolvedJson(const ExperimentConfig& config);

/// A configuration stored by a state folder (service.json, live.json) as this build
/// writes it: read back and resolved, so keys added since then appear at their defaults.
/// For comparing a restart's settings with the stored ones.
config::Json storedConfigJson(const config::Json& stored, const std::string& file, const std::string& path);

/// A stored configuration (as storedConfigJson reads it) with `overrides` ("dotted.key=value",
/// as loadExperimentConfig's) applied on top: what a restart with --set runs.
ExperimentConfig storedConfigWith(const config::Json& stored, const std::vector<std::string>& overrides,
                                  const std::string& file, const std::string& path);

/// Fills what a run folder decides: the SUMO task file and trace folder inside `out`
/// (unless set), k = experiment.tasks.
ExperimentConfig withRunFolder(ExperimentConfig config, const std::string& out);

}  // namespace uabs::runner

template <>
struct uabs::config::EnumNames<uabs::runner::TrajectoryLog> {
  static constexpr std::array<std::pair<uabs::runner::TrajectoryLog, const char*>, 3> values{{
      {uabs::runner::TrajectoryLog::All, "all"},
      {uabs::runner::TrajectoryLog::FirstLast, "first_last"},
      {uabs::runner::TrajectoryLog::None, "none"},
  }};
};
