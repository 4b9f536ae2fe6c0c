#pragma once
/// \file fleet_learner.hpp
/// Continual (meta-)learning for a fleet of U UABS (`fleet.learning`, docs/model.md
/// "Fleet learning"). Within task i every UABS u adapts its own policy theta_{u,i,n} from
/// its theta_{u,i}^0 by the learners' task phase (REINFORCE, eqs. (8)-(9), or PPO) on its
/// own episodes (env::runFleetEpisode: one Experience per UABS). What is kept between
/// tasks is the learner's (setup.method: comps, transfer or conventional), shared as the
/// mode says:
///
///   independent  one learner and one initialisation per UABS: UABS u has its own
///                theta_u^0 and (CoMPS) its own experience store; nothing is shared.
///   pooled       one continual learner for the fleet: every UABS's episodes go into one
///                experience store (UABS u's full set of task i under key i U + u) and
///                one initialisation theta^0, meta-updated from it, serves all UABS.
///                Transfer RL: theta^0_{i+1} = mean_u theta*_{u,i}.
///   federated    a store per UABS, and no experience ever leaves its UABS: after task i
///                each UABS meta-updates its copy of theta^0 on its own store, and the
///                copies are averaged (FedAvg) into the next theta^0 of every UABS; the
///                bytes exchanged (U uploads and U downloads of the P parameters as
///                doubles: 2 U P 8) are reported per task. Transfer RL: the theta*_u are
///                averaged the same way.
///
/// With U = 1 all three are the one-UABS learner of the same method exactly (tested): the
/// same seeds, draws, store keys and initialisations.
///
/// The reference methods with a fleet form (fleet_references.hpp: hover, random, greedy,
/// centroid) run through the same class and episode loop, learning nothing, so that every
/// method of an experiment flies the same fleet tasks, seeds and traffic.

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/env/fleet_episode.hpp"
#include "uabs/learn/experience_store.hpp"
#include "uabs/learn/method.hpp"

namespace uabs::learn {

enum class FleetLearning { Independent, Pooled, Federated };

/// Everything a fleet learner needs to run task i (TaskRun's fleet form).
struct FleetTaskRun {
  int index = 0;                          ///< i
  env::FleetEnv* env = nullptr;           ///< the task's fleet environment
  const env::StateEncoder* encoder = nullptr;
  int episodes = 50;                      ///< N
  std::uint64_t seed = 0;                 ///< the experiment seed
  std::function<std::uint64_t(int)> traffic_seed;  ///< SUMO seed of episode n
  /// Optional: every episode's experiences (one per UABS), as they were played.
  std::function<void(int episode, const std::vector<env::Experience>&)> on_episode;
  const std::atomic<bool>* stop = nullptr;  ///< checked after each episode
  env::FleetObserver* observer = nullptr;   ///< optional (the live view)
};

/// What a fleet learner reports about a task.
struct FleetTaskOutcome {
  std::vector<std::vector<double>> packets;  ///< [u][n]: UABS u's packets in episode n
  std::vector<double> fleet_packets;         ///< [n]: sum over the UABS
  std::vector<int> best_episode;             ///< [u]: n*_u = argmax_n packets of UABS u
  std::vector<Eigen::VectorXd> theta0;       ///< [u]: theta_{u,i}^0
  std::vector<Eigen::VectorXd> theta_star;   ///< [u]: theta*_{u,i}
  std::uint64_t bytes_exchanged = 0;         ///< federated: this task's (0 otherwise)
  config::Json extras = config::Json::object();  ///< CoMPS: "meta_update" per learner
  bool aborted = false;
  double seconds = 0.0;
  double meanPackets() const;  ///< mean_n fleet_packets[n]
  int bestEpisode() const;     ///< argmax_n fleet_packets[n], the first on ties (0 when none)
};

class FleetLearner {
 public:
  /// `setup.method` is comps, transfer, conventional or a fleet reference (ConfigError
  /// otherwise); a store folder per store under setup.store_folder ("uabs_<u>"
  /// independent and federated, "fleet" pooled).
  FleetLearner(const MethodSetup& setup, FleetLearning mode, int fleet_size);
  ~FleetLearner();
  FleetLearner(const FleetLearner&) = delete;
  FleetLearner& operator=(const FleetLearner&) = delete;

  /// Runs task `run.index` for `run.episodes` episodes with every UABS learning.
  FleetTaskOutcome runTask(const FleetTaskRun& run);

  FleetLearning mode() const noexcept;
  int fleetSize() const noexcept;
  /// theta_{u,i+1}^0: where UABS u starts the next task (empty before the first task for
  /// methods that draw it then).
  Eigen::VectorXd nextInitialisation(int u) const;
  /// The method's registered name (setup.method), and whether it learns (not a reference).
  const std::string& method() const noexcept;
  bool learns() const noexcept;
  /// The initialisations kept between tasks: U independent, 1 pooled and federated.
  int initialisations() const noexcept;
  /// Replaces kept initialisation k (the live mode over ranks: the ranks' average); false,
  /// changing nothing, when the method keeps none yet.
  bool replaceInitialisation(int k, const Eigen::VectorXd& theta0);
  /// What each UABS would fly now (the live mode): theta*_{u,i} of the last finished task
  /// when `adapted` (and there is one), else theta_{u,i+1}^0 (a fresh draw when nothing is
  /// kept); empty for a reference.
  std::vector<Eigen::VectorXd> deployable(bool adapted) const;
  /// A self-contained fleet actor (it shares nothing with the learner, so the live loop
  /// flies it while the learner learns): pi_{theta_u} for UABS u, sampled or argmax, with
  /// `thetas` (null: deployable(false)); a reference flies its own fleet form.
  std::unique_ptr<env::FleetActor> makeActor(const std::vector<Eigen::VectorXd>* thetas, bool argmax) const;
  /// Checkpoint (the live mode): the kept initialisations, the last theta*_u and the next
  /// task's index into `folder` (atomic files); the experience stores are on disk already.
  void saveState(const std::filesystem::path& folder) const;
  void loadState(const std::filesystem::path& folder);
  /// The experience stores (CoMPS): U independent and federated, 1 pooled; 0 otherwise.
  int stores() const noexcept;
  const ExperienceStore& store(int k) const;
  /// The store UABS u's experience goes to.
  int storeOf(int u) const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uabs::learn

template <>
struct uabs::config::EnumNames<uabs::learn::FleetLearning> {
  static constexpr std::array<std::pair<uabs::learn::FleetLearning, const char*>, 3> values{{
      {uabs::learn::FleetLearning::Independent, "independent"},
      {uabs::learn::FleetLearning::Pooled, "pooled"},
      {uabs::learn::FleetLearning::Federated, "federated"},
  }};
};
