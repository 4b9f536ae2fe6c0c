// CoMPS's end of a task: keep E_i and E*_i, then meta-update theta^0 (eq. (15)) from the
// store alone.

#include "comps_task_end.hpp"

namespace uabs::learn {

namespace {
constexpr std::uint64_t kMetaStream = 0xC0475;
constexpr std::uint64_t kReservoirStream = 0x5E5E;
}  // namespace

void keepTaskExperience(ExperienceStore& store, std::int64_t key, const std::vector<env::Experience>& full_set, int best,
                        const CompsConfig& c, std::uint64_t seed) {
  bool keep = true;
  if (c.max_stored_tasks > 0 && static_cast<int>(store.size()) >= c.max_stored_tasks) {
    Rng r(deriveSeed(deriveSeed(seed, kReservoirStream), static_cast<std::uint64_t>(key)));
    const auto slot = r.uniformInt(static_cast<std::uint64_t>(key) + 1);
    keep = slot < static_cast<std::uint64_t>(c.max_stored_tasks);
    if (keep) store.remove(store.keys()[static_cast<std::size_t>(slot)]);
  }
  if (keep) store.add(key, full_set, best);
}

config::Json metaUpdateAfterTask(const policy::MlpPolicy& policy, Eigen::VectorXd& theta0, const ExperienceStore& store,
                                 const CompsConfig& c, const ReinforceConfig& r, Optimizer& meta_optimizer,
                                 SkilledChooser& skilled, std::uint64_t seed, int task) {
  Rng rng(deriveSeed(deriveSeed(seed, kMetaStream), static_cast<std::uint64_t>(task)));
  const double eta = c.inner_learning_rate.value_or(r.learning_rate);
  meta_optimizer.reset();
  const InnerRule rule{c.inner_step, r.optimizer};
  const MetaUpdateStats m = metaUpdate(policy, theta0, store, c, r.discount, eta, meta_optimizer, rng, r.returns, rule, &skilled);
  return config::Json{{"iterations", m.iterations}, {"first_loss", m.first_loss}, {"last_loss", m.last_loss},
                      {"seconds", m.seconds}};
}

}  // namespace uabs::learn
