#pragma once
/// \file ppo_config.hpp
/// PPO's settings (ppo.hpp), a part of ReinforceConfig.

#include "uabs/core/config_fields.hpp"

namespace uabs::learn {

struct PpoConfig {
  int epochs = 4;                    ///< gradient steps on each episode's clipped surrogate
  double clip = 0.2;                 ///< epsilon: the ratio is clipped to [1 - eps, 1 + eps]
  double gae_lambda = 0.95;          ///< lambda of GAE (1 = returns minus the baseline)
  bool normalize_advantages = true;  ///< standardise the advantages within the episode
  double baseline_ridge = 1e-5;      ///< ridge term of the linear value baseline's least squares
  int baseline_episodes = 5;         ///< the baseline is fitted on the last this many episodes

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("epochs", epochs, between(1, 1000), "PPO: gradient steps on each episode's clipped surrogate");
    v("clip", clip, between(0.0, 10.0), "PPO: epsilon, the ratio pi/pi_old is clipped to [1 - eps, 1 + eps]");
    v("gae_lambda", gae_lambda, probability(), "PPO: lambda of the generalised advantage estimate");
    v("normalize_advantages", normalize_advantages, any(), "PPO: standardise the advantages within the episode");
    v("baseline_ridge", baseline_ridge, positive(), "PPO: ridge term of the linear value baseline (least squares)");
    v("baseline_episodes", baseline_episodes, between(1, 100000),
      "PPO: the value baseline is fitted on the task's last this many episodes");
  }
};

}  // namespace uabs::learn
