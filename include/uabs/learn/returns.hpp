#pragma once
/// \file returns.hpp
/// The weights that multiply grad log pi in eq. (8) and eq. (13): the returns G[t]
/// (env::discountedReturns), raw or standardised within the episode.

#include <Eigen/Core>

#include "uabs/core/config_fields.hpp"
#include "uabs/env/experience.hpp"

namespace uabs::learn {

/// What multiplies grad log pi in eq. (8) and eq. (13).
enum class ReturnWeights {
  Raw,         ///< G[t] itself: the paper's eq. (8)
  Normalized,  ///< (G[t] - mean_t G) / std_t G within the episode (a baseline and a scale; docs/model.md)
};

/// The weights of eq. (8) for one episode's rewards.
Eigen::VectorXd returnWeights(const Eigen::VectorXd& rewards, double gamma, ReturnWeights kind);

}  // namespace uabs::learn

template <>
struct uabs::config::EnumNames<uabs::learn::ReturnWeights> {
  static constexpr std::array<std::pair<uabs::learn::ReturnWeights, const char*>, 2> values{{
      {uabs::learn::ReturnWeights::Raw, "raw"},
      {uabs::learn::ReturnWeights::Normalized, "normalized"},
  }};
};
