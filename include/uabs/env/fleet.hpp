#pragma once
/// \file fleet.hpp
/// The fleet's settings: the `fleet` section of a configuration (docs/model.md, "Fleet").
/// The defaults are the paper's one UABS; U = fleet.size = 1 changes nothing.
///
///   size            U, the number of UABS
///   min_separation  the least ground distance between two UABS [m]: starts are drawn at
///                   least this far apart, and a move that would bring two UABS closer
///                   becomes hover
///   starts          p_u[0] of UABS 1..U-1; [] = drawn per task (tasks::placeFleet), UABS 0
///                   starts at task.uabs.start as in the paper
///   c_max           C_max of UABS 0..U-1; [] = the task's C_max for every UABS
///   association     which UABS serves a GUE (association.hpp: best_snr, nearest)
///   channel         orthogonal: the paper's SNR per link, no interference;
///                   co_channel: SINR with the other UABS as interferers

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/core/geometry.hpp"
#include "uabs/env/association.hpp"

namespace uabs::env {

enum class FleetChannel {
  Orthogonal,  ///< each UABS its own band: the SNR of eq. (7) per link (the paper)
  CoChannel,   ///< one band: SINR, the other UABS's received power as interference
};

struct FleetConfig {
  int size = 1;                                  ///< U (1: the paper)
  double min_separation = 10.0;                  ///< [m] on the ground
  std::vector<std::array<double, 2>> starts;     ///< p_u[0] of UABS 1..U-1; [] = drawn per task
  std::vector<int> c_max;                        ///< C_max of UABS 0..U-1; [] = the task's for all
  std::string association = "best_snr";          ///< associations.def
  FleetChannel channel = FleetChannel::Orthogonal;

  /// C_max of UABS u: c_max[u], or the task's `task_c_max` when the list is empty.
  int cMaxOf(int u, int task_c_max) const {
    return c_max.empty() ? task_c_max : c_max[static_cast<std::size_t>(u)];
  }

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("size", size, between(1, 1000), "U: number of UABS over the one traffic (1: the paper)");
    v("min_separation", min_separation, nonNegative(),
      "least ground distance between two UABS [m]: starts are drawn this far apart; a move that would bring two "
      "UABS closer becomes hover");
    v("starts", starts, any(),
      "start positions [[x, y], ...] of UABS 1..U-1 [m]; [] = drawn uniformly in the area per task (UABS 0 starts "
      "at task.uabs.start)");
    v("c_max", c_max, between(0, 1000000), "C_max of UABS 0..U-1 (U entries); [] = task.c_max for every UABS");
    v("association", association, any(),
      "which UABS serves a ground user: best_snr (highest SNR among those covering it) or nearest (nearest "
      "covering UABS)");
    v("channel", channel, any(),
      "orthogonal: every UABS its own band, the paper's SNR; co_channel: one band, SINR with the other UABS as "
      "interferers");
  }
  template <class R>
  void validate(const R& r) const {
    if (!starts.empty() && starts.size() + 1 != static_cast<std::size_t>(size))
      r.failField("starts", "has " + std::to_string(starts.size()) + " entries; fleet.size = " + std::to_string(size) +
                                " needs U - 1 = " + std::to_string(size - 1) + " (or none: drawn per task)");
    if (!c_max.empty() && c_max.size() != static_cast<std::size_t>(size))
      r.failField("c_max", "has " + std::to_string(c_max.size()) + " entries; fleet.size = " + std::to_string(size) +
                               " needs U (or none: the task's C_max for every UABS)");
    if (findAssociation(association) == nullptr)
      r.failField("association", "unknown association rule \"" + association + "\" (one of: " + associationNames() + ")");
  }
};

/// Draws p_u[0] of UABS 1..U-1 uniformly in `area`, each at least `min_separation` from
/// `start0` (UABS 0's start) and from those drawn before it (rejection sampling from an
/// Rng seeded with `seed`). Throws an Error naming fleet.size and fleet.min_separation
/// when 10000 tries do not place a UABS.
std::vector<Vec2> drawOtherStarts(const Area& area, const Vec2& start0, int size, double min_separation,
                                  std::uint64_t seed);

/// The first pair of `starts` closer than `min_separation` ("UABS 0 and 2 start 4.1 m
/// apart ..."), or "" when every pair is at least that far apart.
std::string separationProblem(const std::vector<Vec2>& starts, double min_separation);

/// What is wrong with a fleet's starts (UABS 0 first) in `area`, as the key to name and a
/// message: UABS 0 outside ("task.uabs.start"), UABS k > 0 outside ("fleet.starts[k-1]"),
/// two too close ("fleet.starts", separationProblem); nothing when they are fine. The one
/// check of given starts, for the tasks, the live mode and the environment.
struct StartsProblem {
  std::string key;
  std::string message;
};
std::optional<StartsProblem> startsProblem(const std::vector<Vec2>& starts, const Area& area, double min_separation);

}  // namespace uabs::env

template <>
struct uabs::config::EnumNames<uabs::env::FleetChannel> {
  static constexpr std::array<std::pair<uabs::env::FleetChannel, const char*>, 2> values{{
      {uabs::env::FleetChannel::Orthogonal, "orthogonal"},
      {uabs::env::FleetChannel::CoChannel, "co_channel"},
  }};
};
