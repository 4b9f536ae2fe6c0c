#pragma once
/// \file state_encoder.hpp
/// Turns the state s[t] = (p_u[t], p[t]) into the fixed-size input of the policy network,
/// whatever the number of GUEs. Every encoder here is invariant to the order of the GUEs
/// (it counts vehicles per cell), so the policy does not depend on vehicle ids.
///
/// Kinds:
///  - occupancy_grid: the area cut into cells_x x cells_y cells, log(1 + vehicles in
///    the cell) per cell (GUEs outside the area count in the nearest border cell);
///  - relative_grid: the same counts on a grid centred on the UABS spanning twice the
///    area in each direction (so every GUE in the area is seen), which makes "move
///    towards the vehicles" the same function wherever the UABS is.
/// Optional extra features: the UABS position scaled to [-1, 1]^2; a one-hot grid of the
/// UABS cell (occupancy_grid only); the elapsed fraction t / T.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "uabs/core/config_fields.hpp"
#include "uabs/env/observation.hpp"

namespace uabs::env {

enum class EncoderKind { OccupancyGrid, RelativeGrid };

struct EncoderConfig {
  EncoderKind kind = EncoderKind::RelativeGrid;
  int cells_x = 8;
  int cells_y = 8;
  bool uabs_position = true;
  bool uabs_cell = false;
  bool time_fraction = false;

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("kind", kind, any(), "occupancy_grid (absolute cells) or relative_grid (cells centred on the UABS)");
    v("cells_x", cells_x, between(1, 1000), "grid cells along x");
    v("cells_y", cells_y, between(1, 1000), "grid cells along y");
    v("uabs_position", uabs_position, any(), "append the UABS position scaled to [-1, 1]^2");
    v("uabs_cell", uabs_cell, any(), "append a one-hot grid of the UABS cell (occupancy_grid only)");
    v("time_fraction", time_fraction, any(), "append t / T (not part of the paper's state)");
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

/// The grid encoders described above.
class GridEncoder final : public StateEncoder {
 public:
  explicit GridEncoder(EncoderConfig config);
  int dim() const override { return dim_; }
  void encode(const Observation& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  std::string describe() const override;
  const EncoderConfig& config() const noexcept { return config_; }

 private:
  EncoderConfig config_;
  int dim_;
};

std::unique_ptr<StateEncoder> makeEncoder(const EncoderConfig& config);

}  // namespace uabs::env

template <>
struct uabs::config::EnumNames<uabs::env::EncoderKind> {
  static constexpr std::array<std::pair<uabs::env::EncoderKind, const char*>, 2> values{{
      {uabs::env::EncoderKind::OccupancyGrid, "occupancy_grid"},
      {uabs::env::EncoderKind::RelativeGrid, "relative_grid"},
  }};
};
