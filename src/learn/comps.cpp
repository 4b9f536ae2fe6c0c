#include "uabs/learn/comps.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>

#include "uabs/learn/experience_store.hpp"
#include "uabs/learn/returns.hpp"

namespace uabs::learn {

// eq. (13)
namespace {

/// D of InnerStepRule::Optimizer for the inner direction u: Adam's first bias-corrected step
/// from zero moments is u / (sqrt(u^2) + eps) elementwise; SGD's is u, shortened to the cap.
Eigen::VectorXd preconditioner(const Eigen::VectorXd& u, const OptimizerConfig& o) {
  if (o.kind == OptimizerKind::Adam) return (u.array().abs() + o.epsilon).inverse().matrix();
  const double norm = u.norm();
  const double s = o.max_gradient_norm > 0.0 && norm > o.max_gradient_norm ? o.max_gradient_norm / norm : 1.0;
  return Eigen::VectorXd::Constant(u.size(), s);
}

}  // namespace

InnerStep innerStep(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta0, const env::Experience& episode,
                    double gamma, double eta, double clip, ReturnWeights returns, const InnerRule& rule) {
  const Eigen::VectorXd G = returnWeights(episode.rewards, gamma, returns);
  const Eigen::VectorXd l = policy.logProbabilities(theta0, episode.states, episode.actions);
  InnerStep s;
  s.rho = (l.array().exp() / episode.behaviour.array()).matrix();
  const Eigen::Index T = G.size();
  s.weight.resize(T);
  s.curvature.resize(T);
  for (Eigen::Index t = 0; t < T; ++t) {
    const bool truncated = clip > 0.0 && s.rho[t] >= clip;
    const double w = truncated ? clip : s.rho[t];
    s.weight[t] = G[t] * w;
    s.curvature[t] = truncated ? 0.0 : G[t] * s.rho[t];
  }
  if (rule.rule == InnerStepRule::Sgd) {
    s.theta = theta0 + eta * policy.logProbGradient(theta0, episode.states, episode.actions, s.weight);
    return s;
  }
  const Eigen::VectorXd u = policy.logProbGradient(theta0, episode.states, episode.actions, s.weight);
  s.scale = preconditioner(u, rule.optimizer);
  s.theta = theta0 + eta * s.scale.cwiseProduct(u);
  return s;
}

// eq. (14)
double behaviourCloningLoss(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta, const env::Experience& skilled) {
  return -policy.logProbabilities(theta, skilled.states, skilled.actions).sum();
}

MetaGradient metaGradient(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta0, const env::Experience& episode,
                          const env::Experience& skilled, double gamma, double eta, double clip, bool second_order,
                          ReturnWeights returns, const InnerRule& rule) {
  const InnerStep inner = innerStep(policy, theta0, episode, gamma, eta, clip, returns, rule);
  MetaGradient m;
  m.loss = behaviourCloningLoss(policy, inner.theta, skilled);
  const Eigen::VectorXd minus_one = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(skilled.actions.size()), -1.0);
  const Eigen::VectorXd g = policy.logProbGradient(inner.theta, skilled.states, skilled.actions, minus_one);
  if (!second_order) {
    m.gradient = g;
    return m;
  }
  // (I + eta du/dtheta0) g, du/dtheta0 symmetric (see the header); with a preconditioner D
  // (held constant): (I + eta D du/dtheta0)^T g = g + eta du/dtheta0 (D g).
  if (inner.scale.size() == 0) {
    m.gradient = g + eta * policy.logProbHvp(theta0, episode.states, episode.actions, inner.weight, inner.curvature, g);
    return m;
  }
  const Eigen::VectorXd Dg = inner.scale.cwiseProduct(g);
  m.gradient = g + eta * policy.logProbHvp(theta0, episode.states, episode.actions, inner.weight, inner.curvature, Dg);
  return m;
}

std::vector<int> SkilledChooser::candidates(const ExperienceStore& store, std::int64_t key) {
  switch (set_) {
    case SkilledSet::Best:
      return {store.skilledIndex(key)};
    case SkilledSet::Latest:
      return {store.episodeCount(key) - 1};
    case SkilledSet::TopK:
      break;
  }
  auto it = ranked_.find(key);
  if (it == ranked_.end()) {
    const int n = store.episodeCount(key);
    std::vector<double> packets(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) packets[static_cast<std::size_t>(i)] = store.loadEpisode(key, i).packets();
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    // best first; ties to the earlier episode (as n* = argmax takes the first maximum)
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return packets[static_cast<std::size_t>(a)] > packets[static_cast<std::size_t>(b)]; });
    order.resize(static_cast<std::size_t>(std::min(n, k_)));
    it = ranked_.emplace(key, std::move(order)).first;
  }
  return it->second;
}

env::Experience SkilledChooser::choose(const ExperienceStore& store, std::int64_t key, Rng& rng) {
  if (set_ == SkilledSet::Best) return store.loadSkilled(key);
  const std::vector<int> c = candidates(store, key);
  const std::size_t j = c.size() > 1 ? static_cast<std::size_t>(rng.uniformInt(c.size())) : 0;
  return store.loadEpisode(key, c[j]);
}

// eq. (15)
MetaUpdateStats metaUpdate(const policy::MlpPolicy& policy, Eigen::VectorXd& theta0, const ExperienceStore& store,
                           const CompsConfig& config, double gamma, double eta, Optimizer& meta_optimizer, Rng& rng,
                           ReturnWeights returns, const InnerRule& rule, SkilledChooser* skilled_chooser) {
  MetaUpdateStats stats;
  if (store.empty() || config.meta_iterations <= 0) return stats;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::int64_t> keys = store.keys();
  const std::size_t B = static_cast<std::size_t>(config.meta_batch_tasks);
  std::vector<std::size_t> order(keys.size());
  for (int it = 0; it < config.meta_iterations; ++it) {
    // B tasks: without replacement when there are enough, else with.
    std::vector<std::size_t> batch;
    if (keys.size() >= B) {
      std::iota(order.begin(), order.end(), std::size_t{0});
      for (std::size_t j = 0; j < B; ++j) {
        const auto k = j + static_cast<std::size_t>(rng.uniformInt(static_cast<std::uint64_t>(keys.size() - j)));
        std::swap(order[j], order[k]);
        batch.push_back(order[j]);
      }
    } else {
      for (std::size_t j = 0; j < B; ++j) batch.push_back(static_cast<std::size_t>(rng.uniformInt(keys.size())));
    }
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(theta0.size());
    double loss = 0.0;
    for (const std::size_t b : batch) {
      const std::int64_t key = keys[b];
      const int n = static_cast<int>(rng.uniformInt(static_cast<std::uint64_t>(store.episodeCount(key))));
      const env::Experience episode = store.loadEpisode(key, n);
      const env::Experience skilled =
          skilled_chooser != nullptr ? skilled_chooser->choose(store, key, rng) : store.loadSkilled(key);
      const MetaGradient m = metaGradient(policy, theta0, episode, skilled, gamma, eta, config.importance_clip,
                                          config.second_order, returns, rule);
      sum += m.gradient;
      loss += m.loss;
    }
    const double inv = 1.0 / static_cast<double>(batch.size());
    loss *= inv;
    if (it == 0) stats.first_loss = loss;
    stats.last_loss = loss;
    meta_optimizer.ascend(theta0, -inv * sum);  // descend the behaviour-cloning loss
    ++stats.iterations;
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

}  // namespace uabs::learn
