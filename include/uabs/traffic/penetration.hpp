#pragma once
/// \file penetration.hpp
/// Penetration-rate selection: which of a scenario's own vehicles are ground users (GUEs,
/// served by the UABS) and which are background traffic.
///
/// A vehicle is a ground user when u(seed, name) < rate, where u is a uniform number in
/// [0, 1) computed from the task's selection seed and the vehicle's SUMO id (a hash). So
/// the choice
///  - depends only on (seed, id): the same vehicles are ground users in every episode of a
///    task, whatever the SUMO seed, the backend or the order in which vehicles depart;
///  - is a Bernoulli(rate) draw per vehicle: over n vehicles the fraction of ground users
///    is rate +- sqrt(rate (1 - rate) / n);
///  - is nested: a vehicle chosen at rate r is also chosen at every rate above r.

#include <cstdint>
#include <string_view>

namespace uabs::traffic {

/// Uniform in [0, 1), a hash of (seed, name) (FNV-1a of the name mixed with splitmix64).
double selectionUniform(std::uint64_t seed, std::string_view name) noexcept;

/// True when the vehicle `name` is a ground user at penetration rate `rate` in [0, 1].
inline bool isGroundUser(std::uint64_t seed, std::string_view name, double rate) noexcept {
  if (rate >= 1.0) return true;
  if (rate <= 0.0) return false;
  return selectionUniform(seed, name) < rate;
}

}  // namespace uabs::traffic
