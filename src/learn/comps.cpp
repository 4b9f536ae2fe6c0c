#include "uabs/learn/comps.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>

#include "uabs/learn/experience_store.hpp"
#include "uabs/learn/returns.hpp"

namespace uabs::learn {

// eq. (13)
InnerStep innerStep(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta0, const env::Experience& episode,
                    double gamma, double eta, double clip, ReturnWeights returns) {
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
  s.theta = theta0 + eta * policy.logProbGradient(theta0, episode.states, episode.actions, s.weight);
  return s;
}

// eq. (14)
double behaviourCloningLoss(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta, const env::Experience& skilled) {
  return -policy.logProbabilities(theta, skilled.states, skilled.actions).sum();
}

MetaGradient metaGradient(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta0, const env::Experience& episode,
                          const env::Experience& skilled, double gamma, double eta, double clip, bool second_order,
                          ReturnWeights returns) {
  const InnerStep inner = innerStep(policy, theta0, episode, gamma, eta, clip, returns);
  MetaGradient m;
  m.loss = behaviourCloningLoss(policy, inner.theta, skilled);
  const Eigen::VectorXd minus_one = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(skilled.actions.size()), -1.0);
  const Eigen::VectorXd g = policy.logProbGradient(inner.theta, skilled.states, skilled.actions, minus_one);
  if (!second_order) {
    m.gradient = g;
    return m;
  }
  // (I + eta du/dtheta0) g, du/dtheta0 symmetric (see the header).
  m.gradient = g + eta * policy.logProbHvp(theta0, episode.states, episode.actions, inner.weight, inner.curvature, g);
  return m;
}

// eq. (15)
MetaUpdateStats metaUpdate(const policy::MlpPolicy& policy, Eigen::VectorXd& theta0, const ExperienceStore& store,
                           const CompsConfig& config, double gamma, double eta, Optimizer& meta_optimizer, Rng& rng,
                           ReturnWeights returns) {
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
      const env::Experience skilled = store.loadSkilled(key);
      const MetaGradient m =
          metaGradient(policy, theta0, episode, skilled, gamma, eta, config.importance_clip, config.second_order, returns);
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
