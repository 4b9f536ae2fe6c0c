#include "uabs/env/state_encoder.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "uabs/core/error.hpp"

namespace uabs::env {

namespace {
int cellIndex(double u, int cells) {  // u in [0, 1] -> 0..cells-1, outside clamps
  const int k = static_cast<int>(std::floor(u * cells));
  return std::clamp(k, 0, cells - 1);
}
double scaled(double v, double lo, double extent) {  // [lo, lo + extent] -> [-1, 1], outside clamps
  return std::clamp(2.0 * (v - lo) / extent - 1.0, -1.0, 1.0);
}
}  // namespace

PositionsEncoder::PositionsEncoder(EncoderConfig config, int fleet_size)
    : config_(config), others_(config.other_uabs && fleet_size > 1 ? fleet_size - 1 : 0) {
  dim_ = 3 * config_.max_users + (config_.uabs_position ? 2 : 0) + (config_.time_fraction ? 1 : 0) + 2 * others_;
}

void PositionsEncoder::encode(const Observation& s, Eigen::Ref<Eigen::VectorXd> out) const {
  const Area& a = *s.area;
  out.setZero();
  if (s.vehicles != nullptr && !s.vehicles->empty()) {
    // Nearest to the UABS first; ties by position, then id, so the order (and the features)
    // never depends on how the traffic lists the GUEs or on their ids.
    struct Entry {
      double d2, x, y;
      std::uint32_t id;
    };
    std::vector<Entry> e;
    e.reserve(s.vehicles->size());
    for (const auto& v : *s.vehicles) {
      const double dx = v.position.x() - s.uabs.x();
      const double dy = v.position.y() - s.uabs.y();
      e.push_back({dx * dx + dy * dy, v.position.x(), v.position.y(), v.id});
    }
    const auto before = [](const Entry& l, const Entry& r) {
      return std::tie(l.d2, l.x, l.y, l.id) < std::tie(r.d2, r.x, r.y, r.id);
    };
    const std::size_t n = std::min<std::size_t>(e.size(), static_cast<std::size_t>(config_.max_users));
    std::partial_sort(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(n), e.end(), before);
    for (std::size_t g = 0; g < n; ++g) {
      const auto k = static_cast<Eigen::Index>(3 * g);
      out[k] = scaled(e[g].x, a.x_min, a.width());
      out[k + 1] = scaled(e[g].y, a.y_min, a.height());
      out[k + 2] = 1.0;
    }
  }
  Eigen::Index k = 3 * config_.max_users;
  if (config_.uabs_position) {
    out[k++] = scaled(s.uabs.x(), a.x_min, a.width());
    out[k++] = scaled(s.uabs.y(), a.y_min, a.height());
  }
  if (config_.time_fraction) out[k++] = s.horizon > 0 ? static_cast<double>(s.t) / s.horizon : 0.0;
  if (others_ > 0 && static_cast<int>(s.others.size()) != others_)
    throw Error("positions encoder: made for " + std::to_string(others_) + " other UABS, the state has " +
                std::to_string(s.others.size()));
  for (int j = 0; j < others_; ++j) {
    const Vec2& o = s.others[static_cast<std::size_t>(j)];
    out[k++] = scaled(o.x(), a.x_min, a.width());
    out[k++] = scaled(o.y(), a.y_min, a.height());
  }
}

std::string PositionsEncoder::describe() const {
  std::string s = "positions " + std::to_string(config_.max_users) + " nearest";
  if (config_.uabs_position) s += " +uabs_xy";
  if (config_.time_fraction) s += " +t/T";
  if (others_ > 0) s += " +" + std::to_string(others_) + " other uabs_xy";
  return s + " (" + std::to_string(dim_) + " features)";
}

GridEncoder::GridEncoder(EncoderConfig config, int fleet_size)
    : config_(config), others_(config.other_uabs && fleet_size > 1) {
  const int cells = config_.cells_x * config_.cells_y;
  dim_ = cells + (config_.uabs_position ? 2 : 0) + (config_.uabs_cell ? cells : 0) + (config_.time_fraction ? 1 : 0) +
         (others_ ? cells : 0);
}

// The cell of a point: absolute cells of the area, or (relative) [-W, W] x [-H, H] around the UABS.
int GridEncoder::cellOf(const Vec2& p, const Observation& s) const {
  const Area& a = *s.area;
  double ux = 0.0;
  double uy = 0.0;
  if (config_.kind == EncoderKind::OccupancyGrid) {
    ux = (p.x() - a.x_min) / a.width();
    uy = (p.y() - a.y_min) / a.height();
  } else {
    ux = 0.5 + 0.5 * (p.x() - s.uabs.x()) / a.width();
    uy = 0.5 + 0.5 * (p.y() - s.uabs.y()) / a.height();
  }
  return cellIndex(uy, config_.cells_y) * config_.cells_x + cellIndex(ux, config_.cells_x);
}

void GridEncoder::encode(const Observation& s, Eigen::Ref<Eigen::VectorXd> out) const {
  const Area& a = *s.area;
  const int nx = config_.cells_x;
  const int ny = config_.cells_y;
  const int cells = nx * ny;
  out.setZero();
  auto grid = out.head(cells);
  if (s.vehicles != nullptr)
    for (const auto& v : *s.vehicles) grid[cellOf(v.position, s)] += 1.0;
  grid = grid.array().log1p();
  Eigen::Index k = cells;
  const double px = (s.uabs.x() - a.x_min) / a.width();
  const double py = (s.uabs.y() - a.y_min) / a.height();
  if (config_.uabs_position) {
    out[k++] = 2.0 * px - 1.0;
    out[k++] = 2.0 * py - 1.0;
  }
  if (config_.uabs_cell) {
    out[k + cellIndex(py, ny) * nx + cellIndex(px, nx)] = 1.0;
    k += cells;
  }
  if (config_.time_fraction) out[k++] = s.horizon > 0 ? static_cast<double>(s.t) / s.horizon : 0.0;
  if (others_) {
    auto others = out.segment(k, cells);
    for (const Vec2& o : s.others) others[cellOf(o, s)] += 1.0;
    others = others.array().log1p();
  }
}

std::string GridEncoder::describe() const {
  std::string s = config::enumName(config_.kind) + " " + std::to_string(config_.cells_x) + "x" +
                  std::to_string(config_.cells_y);
  if (config_.uabs_position) s += " +uabs_xy";
  if (config_.uabs_cell) s += " +uabs_cell";
  if (config_.time_fraction) s += " +t/T";
  if (others_) s += " +other uabs grid";
  return s + " (" + std::to_string(dim_) + " features)";
}

std::unique_ptr<StateEncoder> makeEncoder(const EncoderConfig& config, int fleet_size) {
  if (config.kind == EncoderKind::Positions) return std::make_unique<PositionsEncoder>(config, fleet_size);
  return std::make_unique<GridEncoder>(config, fleet_size);
}

}  // namespace uabs::env
