// Fleet learning (fleet_learner.hpp): every UABS adapts its own policy within a task; what
// is kept between tasks is shared as fleet.learning says (independent, pooled, federated).

#include "uabs/learn/fleet_learner.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <string>

#include "comps_task_end.hpp"
#include "uabs/core/binary_io.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/learn/actors.hpp"
#include "uabs/learn/adaptation.hpp"
#include "uabs/learn/comps.hpp"
#include "uabs/learn/fleet_references.hpp"
#include "uabs/learn/reinforce.hpp"
#include "uabs/learn/task_phase.hpp"

namespace uabs::learn {

namespace {

constexpr std::uint64_t kMemberStream = 0xF1EE7000;

enum class Keeps { Nothing, Adapted, Meta };  // conventional and the references, transfer, comps

/// The seed of UABS u's own learner: the experiment seed for UABS 0 (so U = 1 is the
/// one-UABS learner), a derived one for the others.
std::uint64_t memberSeed(std::uint64_t seed, int u) {
  return u == 0 ? seed : deriveSeed(seed, kMemberStream + static_cast<std::uint64_t>(u));
}

/// pi_{theta_u} with its own copy of the network and of every theta_u (makeActor).
class OwnedFleetPolicyActor final : public env::FleetActor {
 public:
  OwnedFleetPolicyActor(const policy::MlpPolicy& policy, std::vector<Eigen::VectorXd> thetas, bool argmax)
      : policy_(policy), thetas_(std::move(thetas)), argmax_(argmax), probs_(policy.numActions()) {}
  env::ActionChoice act(const Eigen::VectorXd& x, const env::FleetEnv&, int agent, Rng& rng) override {
    const Eigen::VectorXd& theta = thetas_.at(static_cast<std::size_t>(agent));
    if (!argmax_) {
      double p = 0.0;
      const int a = policy_.sample(theta, x, rng, &p);
      return {a, p};
    }
    policy_.probabilities(theta, x, probs_);  // as PolicyActor's argmax
    Eigen::Index best = 0;
    probs_.maxCoeff(&best);
    return {static_cast<int>(best), probs_[best]};
  }

 private:
  policy::MlpPolicy policy_;
  std::vector<Eigen::VectorXd> thetas_;
  bool argmax_;
  Eigen::VectorXd probs_;
};

/// The mean of the vectors: FedAvg's (and pooled transfer's) one initialisation. For one
/// vector it is that vector exactly (x / 1.0 == x).
Eigen::VectorXd average(const std::vector<Eigen::VectorXd>& v) {
  Eigen::VectorXd sum = v.front();
  for (std::size_t k = 1; k < v.size(); ++k) sum += v[k];
  return sum / static_cast<double>(v.size());
}

}  // namespace

struct FleetLearner::Impl {
  MethodSetup setup;
  FleetLearning mode;
  int U;
  Keeps keeps = Keeps::Nothing;
  policy::MlpPolicy policy;
  ReinforceConfig reinforce;
  CompsConfig comps;
  std::vector<std::unique_ptr<TaskPhase>> phases;  ///< one within-task learner per UABS
  std::vector<Eigen::VectorXd> carried;  ///< the initialisation(s) kept: U independent, 1 shared
  std::vector<std::unique_ptr<ExperienceStore>> stores;  ///< CoMPS: U, or 1 pooled
  std::vector<std::unique_ptr<Optimizer>> meta_optimizers;  ///< one per initialisation meta-updated
  std::vector<std::unique_ptr<SkilledChooser>> skilled;     ///< one per store
  std::unique_ptr<env::FleetActor> reference;  ///< a reference method's fleet form (nothing learned)
  std::vector<Eigen::VectorXd> last_adapted;   ///< theta*_u of the last finished task (the live mode flies it)
  int next_task = 0;                           ///< i + 1 after task i finished

  Impl(const MethodSetup& s, FleetLearning m, int u)
      : setup(s), mode(m), U(u), policy(s.input_dim, env::kNumActions, s.policy),
        reinforce(s.section<ReinforceConfig>("reinforce")) {
    if (U < 1) throw Error("fleet learner: fleet.size must be at least 1");
    if (s.method == "comps") keeps = Keeps::Meta;
    else if (s.method == "transfer") keeps = Keeps::Adapted;
    else if (isFleetReference(s.method))
      reference = makeFleetReference(s.method);
    else if (s.method != "conventional")
      throw ConfigError("", "experiment.methods", "a fleet flies comps, transfer, conventional or a reference "
                        "with a fleet form, not \"" + s.method + "\"");
    if (!reference)
      for (int k = 0; k < U; ++k) phases.push_back(makeTaskPhase(policy, reinforce));
    carried.resize(shared() ? 1 : static_cast<std::size_t>(U));
    if (keeps == Keeps::Meta) makeStores();
  }

  bool shared() const noexcept { return mode != FleetLearning::Independent; }
  std::size_t learnerOf(int u) const noexcept { return shared() ? 0 : static_cast<std::size_t>(u); }
  int storeOf(int u) const noexcept { return mode == FleetLearning::Pooled ? 0 : u; }
  /// The seed of UABS u's initialisation: shared ones the experiment seed's.
  std::uint64_t seedOf(int u) const { return shared() ? setup.seed : memberSeed(setup.seed, u); }
  /// The seed of store k's reservoir and meta-update draws: the pooled store the experiment seed's.
  std::uint64_t storeSeed(int k) const { return mode == FleetLearning::Pooled ? setup.seed : memberSeed(setup.seed, k); }

  void makeStores() {
    comps = setup.section<CompsConfig>("comps");
    const int n = mode == FleetLearning::Pooled ? 1 : U;
    for (int k = 0; k < n; ++k) {
      const auto folder = setup.store_folder / (mode == FleetLearning::Pooled ? std::string("fleet") : "uabs_" + std::to_string(k));
      stores.push_back(std::make_unique<ExperienceStore>(folder));
      skilled.push_back(std::make_unique<SkilledChooser>(comps.skilled, comps.skilled_k));
      meta_optimizers.push_back(std::make_unique<Optimizer>(comps.meta_optimizer, comps.meta_learning_rate));
    }
  }

  /// theta_{u,i}^0, as the one-UABS learner of the method chooses it.
  Eigen::VectorXd initialisation(int u, int task) {
    Eigen::VectorXd& kept = carried[learnerOf(u)];
    const auto fresh = [&] { return freshInitialisation(policy, seedOf(u), task); };
    if (keeps == Keeps::Nothing) return fresh();
    if (keeps == Keeps::Meta && kept.size() == 0) kept = fresh();
    return kept.size() > 0 ? kept : fresh();
  }

  void endTask(int task, std::vector<std::vector<env::Experience>>& kept, FleetTaskOutcome& out);
  void endCompsTask(int task, std::vector<std::vector<env::Experience>>& kept, FleetTaskOutcome& out);
};

void FleetLearner::Impl::endTask(int task, std::vector<std::vector<env::Experience>>& kept, FleetTaskOutcome& out) {
  const auto P = static_cast<std::uint64_t>(policy.numParameters());
  if (mode == FleetLearning::Federated && keeps != Keeps::Nothing)
    out.bytes_exchanged = 2 * static_cast<std::uint64_t>(U) * P * sizeof(double);  // U uploads, U downloads
  if (keeps == Keeps::Adapted) {  // transfer: theta^0_{i+1} = theta*_i, own or averaged
    if (shared())
      carried[0] = average(out.theta_star);
    else
      for (int u = 0; u < U; ++u) carried[static_cast<std::size_t>(u)] = out.theta_star[static_cast<std::size_t>(u)];
  } else if (keeps == Keeps::Meta) {
    endCompsTask(task, kept, out);
  }
}

void FleetLearner::Impl::endCompsTask(int task, std::vector<std::vector<env::Experience>>& kept, FleetTaskOutcome& out) {
  config::Json meta = config::Json::array();
  for (int u = 0; u < U; ++u) {  // E_{u,i} and E*_{u,i} into UABS u's store, or the pooled one
    const auto uu = static_cast<std::size_t>(u);
    const std::int64_t key = mode == FleetLearning::Pooled ? static_cast<std::int64_t>(task) * U + u : task;
    const int k = storeOf(u);
    keepTaskExperience(*stores[static_cast<std::size_t>(k)], key, kept[uu], out.best_episode[uu], comps, storeSeed(k));
    kept[uu].clear();
  }
  if (mode == FleetLearning::Pooled) {
    meta.push_back(metaUpdateAfterTask(policy, carried[0], *stores[0], comps, reinforce, *meta_optimizers[0], *skilled[0],
                                       setup.seed, task));
  } else if (mode == FleetLearning::Independent) {
    for (int u = 0; u < U; ++u) {
      const auto uu = static_cast<std::size_t>(u);
      meta.push_back(metaUpdateAfterTask(policy, carried[uu], *stores[uu], comps, reinforce, *meta_optimizers[uu],
                                         *skilled[uu], storeSeed(u), task));
    }
  } else {  // federated: each UABS meta-updates a copy on its own store; the copies are averaged
    std::vector<Eigen::VectorXd> local(static_cast<std::size_t>(U), carried[0]);
    for (int u = 0; u < U; ++u) {
      const auto uu = static_cast<std::size_t>(u);
      meta.push_back(metaUpdateAfterTask(policy, local[uu], *stores[uu], comps, reinforce, *meta_optimizers[uu],
                                         *skilled[uu], storeSeed(u), task));
    }
    carried[0] = average(local);
  }
  out.extras["meta_update"] = meta;
}

FleetLearner::FleetLearner(const MethodSetup& setup, FleetLearning mode, int fleet_size)
    : impl_(std::make_unique<Impl>(setup, mode, fleet_size)) {}
FleetLearner::~FleetLearner() = default;

FleetLearning FleetLearner::mode() const noexcept { return impl_->mode; }
int FleetLearner::fleetSize() const noexcept { return impl_->U; }
int FleetLearner::stores() const noexcept { return static_cast<int>(impl_->stores.size()); }
const ExperienceStore& FleetLearner::store(int k) const { return *impl_->stores.at(static_cast<std::size_t>(k)); }
int FleetLearner::storeOf(int u) const noexcept { return impl_->storeOf(u); }
Eigen::VectorXd FleetLearner::nextInitialisation(int u) const { return impl_->carried[impl_->learnerOf(u)]; }

double FleetTaskOutcome::meanPackets() const {
  if (fleet_packets.empty()) return 0.0;
  return std::accumulate(fleet_packets.begin(), fleet_packets.end(), 0.0) / static_cast<double>(fleet_packets.size());
}

int FleetTaskOutcome::bestEpisode() const {
  if (fleet_packets.empty()) return 0;
  return static_cast<int>(std::max_element(fleet_packets.begin(), fleet_packets.end()) - fleet_packets.begin());
}

const std::string& FleetLearner::method() const noexcept { return impl_->setup.method; }
bool FleetLearner::learns() const noexcept { return !impl_->reference; }
int FleetLearner::initialisations() const noexcept { return static_cast<int>(impl_->carried.size()); }

bool FleetLearner::replaceInitialisation(int k, const Eigen::VectorXd& theta0) {
  Eigen::VectorXd& kept = impl_->carried.at(static_cast<std::size_t>(k));
  if (kept.size() == 0) return false;
  if (theta0.size() != kept.size())
    throw Error("fleet method " + method() + ": an initialisation of " + std::to_string(theta0.size()) +
                " parameters replaces one of " + std::to_string(kept.size()));
  kept = theta0;
  return true;
}

std::vector<Eigen::VectorXd> FleetLearner::deployable(bool adapted) const {
  const Impl& m = *impl_;
  if (m.reference) return {};
  if (adapted && !m.last_adapted.empty()) return m.last_adapted;
  std::vector<Eigen::VectorXd> out;
  for (int u = 0; u < m.U; ++u) {
    const Eigen::VectorXd& kept = m.carried[m.learnerOf(u)];
    out.push_back(kept.size() > 0 ? kept : freshInitialisation(m.policy, m.seedOf(u), m.next_task));
  }
  return out;
}

std::unique_ptr<env::FleetActor> FleetLearner::makeActor(const std::vector<Eigen::VectorXd>* thetas, bool argmax) const {
  if (impl_->reference) return makeFleetReference(method());
  return std::make_unique<OwnedFleetPolicyActor>(impl_->policy, thetas != nullptr ? *thetas : deployable(false), argmax);
}

namespace {

std::string indexed(const std::string& stem, std::size_t k) { return stem + "_" + std::to_string(k) + ".vec"; }

}  // namespace

void FleetLearner::saveState(const std::filesystem::path& folder) const {
  const Impl& m = *impl_;
  for (std::size_t k = 0; k < m.carried.size(); ++k)
    if (m.carried[k].size() > 0) writeVectorFile(folder / indexed("theta0", k), m.carried[k]);
  for (std::size_t u = 0; u < m.last_adapted.size(); ++u) writeVectorFile(folder / indexed("adapted", u), m.last_adapted[u]);
  writeFileAtomic(folder / "fleet.json", config::Json{{"next_task", m.next_task}, {"fleet_size", m.U},
                                                      {"learning", config::enumName(m.mode)}}.dump() + "\n");
}

void FleetLearner::loadState(const std::filesystem::path& folder) {
  Impl& m = *impl_;
  const auto facts_file = folder / "fleet.json";
  if (!std::filesystem::exists(facts_file)) return;  // nothing learned yet
  const config::Json facts = config::loadJsonFile(facts_file.string());
  if (facts.value("fleet_size", 0) != m.U || facts.value("learning", std::string()) != config::enumName(m.mode))
    throw ConfigError(facts_file.string(), "fleet", "the checkpoint is of another fleet (fleet.size " +
                      std::to_string(facts.value("fleet_size", 0)) + ", fleet.learning " +
                      facts.value("learning", std::string("?")) + ") than the configuration's");
  m.next_task = facts.value("next_task", 0);
  for (std::size_t k = 0; k < m.carried.size(); ++k) {
    const auto f = folder / indexed("theta0", k);
    if (std::filesystem::exists(f)) m.carried[k] = readVectorFile(f);
  }
  m.last_adapted.clear();
  for (std::size_t u = 0; std::filesystem::exists(folder / indexed("adapted", u)); ++u)
    m.last_adapted.push_back(readVectorFile(folder / indexed("adapted", u)));
}

FleetTaskOutcome FleetLearner::runTask(const FleetTaskRun& run) {
  const auto start = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  if (run.env == nullptr || run.env->agents() != m.U)
    throw Error("fleet learner: made for " + std::to_string(m.U) + " UABS, the environment flies another number");
  const auto U = static_cast<std::size_t>(m.U);
  FleetTaskOutcome out;
  out.packets.resize(U);
  out.best_episode.assign(U, 0);
  if (!m.reference)
    for (int u = 0; u < m.U; ++u) out.theta0.push_back(m.initialisation(u, run.index));
  std::vector<Eigen::VectorXd> thetas = out.theta0;  // theta_{u,i,n}
  for (auto& p : m.phases) p->beginTask();
  std::vector<std::vector<env::Experience>> kept(U);
  std::vector<double> best(U, -1.0);
  FleetPolicyActor policy_actor(m.policy, thetas);
  env::FleetActor& actor = m.reference ? *m.reference : static_cast<env::FleetActor&>(policy_actor);
  for (int n = 0; n < run.episodes; ++n) {
    const auto seeds = episodeSeeds(run.seed, run.index, n, run.traffic_seed(n));
    std::vector<env::Experience> e = env::runFleetEpisode(*run.env, *run.encoder, actor, seeds, run.observer);
    double fleet = 0.0;
    for (std::size_t u = 0; u < U; ++u) {
      out.packets[u].push_back(e[u].packets());
      fleet += e[u].packets();
      if (e[u].packets() > best[u]) {  // n*_u, the first one on ties
        best[u] = e[u].packets();
        out.best_episode[u] = n;
      }
    }
    out.fleet_packets.push_back(fleet);
    if (run.on_episode) run.on_episode(n, e);
    for (std::size_t u = 0; u < U && !m.reference; ++u) {
      m.phases[u]->update(thetas[u], e[u]);  // eqs. (8)-(9), or PPO, on UABS u's own episode
      if (m.keeps == Keeps::Meta) kept[u].push_back(std::move(e[u]));
    }
    if (run.stop != nullptr && run.stop->load() && n + 1 < run.episodes) {
      out.aborted = true;
      break;
    }
  }
  out.theta_star = thetas;
  if (!out.aborted && !m.reference) {
    m.endTask(run.index, kept, out);
    m.last_adapted = out.theta_star;
  }
  if (!out.aborted) m.next_task = run.index + 1;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace uabs::learn
