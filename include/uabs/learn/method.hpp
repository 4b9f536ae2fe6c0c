#pragma once
/// \file method.hpp
/// One interface for every method compared on a task stream, so that each sees the same
/// tasks, seeds and traffic and they differ only in how they act and what they learn:
///   conventional  a fresh theta_i^0 for every task (the same distribution each time)
///   transfer      theta_i^0 = theta*_{i-1}, the previous task's result
///   comps         theta_i^0 meta-learned from stored experience (comps.hpp)
///   hover, random, greedy, centroid   reference policies (actors.hpp), no learning
/// Learners run N episodes of REINFORCE (eqs. (8)-(9)) from theta_i^0 on each task.
///
/// The episode loop (Method::runTask, episode_loop.cpp) is written once, apart from the
/// algorithms, as garage keeps its sampler apart from them: a method supplies the hooks
/// beginTask (theta_i^0), actor, afterEpisode (the update) and endTask (what is kept).
/// Methods are registered by name in method_registry.hpp (one line each).

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/env/experience.hpp"
#include "uabs/policy/mlp.hpp"

namespace uabs::learn {

/// One finished episode, as a method reports it.
struct EpisodeRecord {
  int task = 0;
  int episode = 0;
  const env::Experience* experience = nullptr;
  double discounted_return = 0.0;
  env::EpisodeSeeds seeds;
};

class EpisodeSink {
 public:
  virtual ~EpisodeSink() = default;
  virtual void onEpisode(const EpisodeRecord& record) = 0;
};

/// Everything a method needs to run task i.
struct TaskRun {
  int index = 0;                         ///< i
  env::UabsEnv* env = nullptr;           ///< the task's environment (its traffic source)
  const env::StateEncoder* encoder = nullptr;
  int episodes = 50;                     ///< N
  std::uint64_t seed = 0;                ///< the experiment seed
  std::function<std::uint64_t(int)> traffic_seed;  ///< SUMO seed of episode n (same for every method)
  EpisodeSink* sink = nullptr;           ///< optional
  env::StepObserver* observer = nullptr; ///< optional (step logs, live view)
  const std::atomic<bool>* stop = nullptr;  ///< checked after each episode
  bool initial_rollout = false;          ///< also record the argmax trajectory of theta_i^0
};

/// What a method reports about a task.
struct TaskOutcome {
  std::vector<double> packets;       ///< per episode
  std::vector<double> returns;       ///< discounted, per episode
  std::vector<double> coverage;      ///< covered GUE-steps / active GUE-steps, per episode
  int best_episode = 0;              ///< n* = argmax_n packets
  bool aborted = false;              ///< stopped before N episodes (the task must be re-run)
  std::vector<Vec2> initial_trajectory;  ///< argmax rollout of theta_i^0 (learners, if asked)
  std::optional<Eigen::VectorXd> theta0;      ///< theta_i^0 (learners)
  std::optional<Eigen::VectorXd> theta_star;  ///< theta*_i after the N episodes (learners)
  /// Method-specific statistics of the task, a JSON object whose keys go into the task's
  /// log lines as they are (numbers rounded as the logs round them): CoMPS's "meta_update".
  config::Json extras = config::Json::object();
  double seconds = 0.0;
  double meanPackets() const;
};

/// The seeds of episode n of task i: the same for every method.
env::EpisodeSeeds episodeSeeds(std::uint64_t seed, int task, int episode, std::uint64_t traffic_seed);

/// What a method is built from. Its own settings come as JSON: the configuration sections
/// its registry entry names (MethodInfo::settings), read with section<T>(name).
struct MethodSetup {
  std::string method = "conventional";  ///< registered name (method_registry.hpp)
  int input_dim = 0;
  policy::MlpConfig policy;             ///< the network theta parametrises (learners)
  double discount = 0.8;                ///< gamma of the returns every method logs (eq. (8))
  config::Json settings = config::Json::object();  ///< {"reinforce": {...}, "comps": {...}}: the method's sections
  std::uint64_t seed = 0;
  std::filesystem::path store_folder;  ///< CoMPS's experience store

  /// Section `name` of `settings` read into a T (its defaults where a key is absent;
  /// ConfigError naming "<name>.<key>" on a bad value).
  template <class T>
  T section(const std::string& name) const {
    T out;
    const auto it = settings.find(name);
    if (it != settings.end()) config::readConfig(*it, out, "method " + method, name);
    return out;
  }
};

class Method {
 public:
  explicit Method(MethodSetup setup) : setup_(std::move(setup)) {}
  virtual ~Method() = default;
  const std::string& name() const noexcept { return setup_.method; }
  const MethodSetup& setup() const noexcept { return setup_; }

  /// Runs task `run.index` for `run.episodes` episodes: the one episode loop.
  TaskOutcome runTask(const TaskRun& run);

  /// The initialisation the next task will start from (learners), for checkpoints and logs.
  virtual std::optional<Eigen::VectorXd> nextInitialisation() const { return std::nullopt; }
  /// Replaces that initialisation (the live mode over ranks: the average of every rank's,
  /// docs/cluster.md); false, changing nothing, for a method that carries none.
  virtual bool replaceNextInitialisation(const Eigen::VectorXd& /*theta0*/) { return false; }
  /// Checkpoint: what the method keeps between tasks (not the experience store, which is
  /// on disk already). Both must be crash-safe (atomic files).
  virtual void saveState(const std::filesystem::path& /*folder*/) const {}
  virtual void loadState(const std::filesystem::path& /*folder*/) {}

  /// The parameters a learner would fly now (live mode): theta*_i of the last finished
  /// task when `adapted` (and there is one), else the next task's initialisation; null
  /// for reference methods.
  virtual std::optional<Eigen::VectorXd> deployable(bool /*adapted*/) const { return std::nullopt; }
  /// A self-contained actor that flies as this method does with parameters `theta`
  /// (learners: pi_theta, sampled or argmax; null theta: the fresh initialisation of the
  /// next task; reference methods ignore theta). It shares nothing with the method, so
  /// the live mode flies it on one thread while the method learns on another.
  virtual std::unique_ptr<env::Actor> makeActor(const Eigen::VectorXd* theta, bool argmax) const = 0;

 protected:
  /// Before the first episode (learners: theta_i^0 into `out.theta0`, the initial rollout).
  virtual void beginTask(const TaskRun& /*run*/, TaskOutcome& /*out*/) {}
  /// Who acts in the next episode.
  virtual env::Actor& actor() = 0;
  /// After each episode, once it is logged (learners: eqs. (8)-(9)).
  virtual void afterEpisode(env::Experience&& /*episode*/) {}
  /// After the N-th episode (not when stopped early): what is kept for the next task.
  virtual void endTask(const TaskRun& /*run*/, TaskOutcome& /*out*/) {}

  MethodSetup setup_;
};

}  // namespace uabs::learn
