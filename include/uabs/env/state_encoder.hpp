#pragma once
/// \file state_encoder.hpp
/// Turns the state s[t] = (p_u[t], p[t]) into the fixed-size input of the policy network,
/// whatever the number of GUEs. Every encoder here is invariant to the order in which the
/// traffic lists the GUEs and to their vehicle ids, so the policy does not depend on them.
///
/// Kinds:
///  - occupancy_grid: the area cut into cells_x x cells_y cells, log(1 + vehicles in
///    the cell) per cell (GUEs outside the area count in the nearest border cell);
///  - relative_grid: the same counts on a grid centred on the UABS spanning twice the
///    area in each direction (so every GUE in the area is seen), which makes "move
///    towards the vehicles" the same function wherever the UABS is;
///  - positions: the paper's state literally, the GUE positions scaled to [-1, 1]^2 in
///    max_users entries (x, y, present), nearest to the UABS first (ties by position,
///    then by id), absent entries all zeros, GUEs beyond max_users dropped.
/// Optional extra features: the UABS position scaled to [-1, 1]^2; a one-hot grid of the
/// UABS cell (occupancy_grid only); the elapsed fraction t / T; in a fleet (U > 1) the
/// other UABS (other_uabs): grids, a second grid of log(1 + other UABS in the cell) in the
/// same cells; positions, the U - 1 others' positions scaled to [-1, 1]^2 in index order.
/// Layout: [cells or 3 * max_users entries][uabs x, y][uabs cell][t / T][other UABS].
/// For U = 1 every encoder is what it was before the fleet.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "uabs/core/config_fields.hpp"
#include "uabs/env/observation.hpp"

namespace uabs::env {

enum class EncoderKind { OccupancyGrid, RelativeGrid, Positions };

struct EncoderConfig {
  EncoderKind kind = EncoderKind::RelativeGrid;
  int cells_x = 8;
  int cells_y = 8;
  int max_users = 30;
  bool uabs_position = true;
  bool uabs_cell = false;
  bool time_fraction = false;
  bool other_uabs = true;

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("kind", kind, any(),
      "occupancy_grid (absolute cells), relative_grid (cells centred on the UABS) or positions (GUE positions, "
      "nearest first)");
    v("cells_x", cells_x, between(1, 1000), "grid cells along x");
    v("cells_y", cells_y, between(1, 1000), "grid cells along y");
    v("max_users", max_users, between(1, 10000),
      "positions only: G_max entries (x, y, present), nearest first; further GUEs are dropped (30 = the paper's "
      "largest G)");
    v("uabs_position", uabs_position, any(), "append the UABS position scaled to [-1, 1]^2");
    v("uabs_cell", uabs_cell, any(), "append a one-hot grid of the UABS cell (occupancy_grid only)");
    v("time_fraction", time_fraction, any(), "append t / T (not part of the paper's state)");
    v("other_uabs", other_uabs, any(),
      "fleet.size > 1: append the other UABS (grids: a grid of their counts; positions: their positions); U = 1: "
      "nothing");
  }
  template <class R>
  void validate(const R& r) const {
    if (uabs_cell && kind != EncoderKind::OccupancyGrid) r.failField("uabs_cell", "only with kind occupancy_grid");
  }
};

class StateEncoder {
 public:
  virtual ~StateEncoder() = default;
  /// Length of the feature vector.
  virtual int dim() const = 0;
  /// Writes the features of `s` into `out` (size dim()).
  virtual void encode(const Observation& s, Eigen::Ref<Eigen::VectorXd> out) const = 0;
  virtual std::string describe() const = 0;
};

/// The positions encoder described above.
class PositionsEncoder final : public StateEncoder {
 public:
  /// `fleet_size` = U: the others' 2 (U - 1) features when config.other_uabs.
  explicit PositionsEncoder(EncoderConfig config, int fleet_size = 1);
  int dim() const override { return dim_; }
  void encode(const Observation& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  std::string describe() const override;

 private:
  EncoderConfig config_;
  int others_;  ///< U - 1 other UABS encoded (0: none)
  int dim_;
};

/// The grid encoders described above.
class GridEncoder final : public StateEncoder {
 public:
  /// `fleet_size` = U: a grid of the others when U > 1 and config.other_uabs.
  explicit GridEncoder(EncoderConfig config, int fleet_size = 1);
  int dim() const override { return dim_; }
  void encode(const Observation& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  std::string describe() const override;
  const EncoderConfig& config() const noexcept { return config_; }

 private:
  int cellOf(const Vec2& p, const Observation& s) const;

  EncoderConfig config_;
  bool others_;  ///< a grid of the other UABS
  int dim_;
};

/// The encoder of `config` for a fleet of `fleet_size` UABS (1: the paper's one).
std::unique_ptr<StateEncoder> makeEncoder(const EncoderConfig& config, int fleet_size = 1);

}  // namespace uabs::env

template <>
struct uabs::config::EnumNames<uabs::env::EncoderKind> {
  static constexpr std::array<std::pair<uabs::env::EncoderKind, const char*>, 3> values{{
      {uabs::env::EncoderKind::OccupancyGrid, "occupancy_grid"},
      {uabs::env::EncoderKind::RelativeGrid, "relative_grid"},
      {uabs::env::EncoderKind::Positions, "positions"},
  }};
};
