#include "uabs/env/state_encoder.hpp"

#include <algorithm>
#include <cmath>

namespace uabs::env {

namespace {
int cellIndex(double u, int cells) {  // u in [0, 1] -> 0..cells-1, outside clamps
  const int k = static_cast<int>(std::floor(u * cells));
  return std::clamp(k, 0, cells - 1);
}
}  // namespace

GridEncoder::GridEncoder(EncoderConfig config) : config_(config) {
  const int cells = config_.cells_x * config_.cells_y;
  dim_ = cells + (config_.uabs_position ? 2 : 0) + (config_.uabs_cell ? cells : 0) + (config_.time_fraction ? 1 : 0);
}

void GridEncoder::encode(const Observation& s, Eigen::Ref<Eigen::VectorXd> out) const {
  const Area& a = *s.area;
  const int nx = config_.cells_x;
  const int ny = config_.cells_y;
  const int cells = nx * ny;
  out.setZero();
  auto grid = out.head(cells);
  if (s.vehicles != nullptr) {
    for (const auto& v : *s.vehicles) {
      double ux = 0.0;
      double uy = 0.0;
      if (config_.kind == EncoderKind::OccupancyGrid) {
        ux = (v.position.x() - a.x_min) / a.width();
        uy = (v.position.y() - a.y_min) / a.height();
      } else {  // relative: [-W, W] x [-H, H] around the UABS
        ux = 0.5 + 0.5 * (v.position.x() - s.uabs.x()) / a.width();
        uy = 0.5 + 0.5 * (v.position.y() - s.uabs.y()) / a.height();
      }
      grid[cellIndex(uy, ny) * nx + cellIndex(ux, nx)] += 1.0;
    }
  }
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
}

std::string GridEncoder::describe() const {
  std::string s = config::enumName(config_.kind) + " " + std::to_string(config_.cells_x) + "x" +
                  std::to_string(config_.cells_y);
  if (config_.uabs_position) s += " +uabs_xy";
  if (config_.uabs_cell) s += " +uabs_cell";
  if (config_.time_fraction) s += " +t/T";
  return s + " (" + std::to_string(dim_) + " features)";
}

std::unique_ptr<StateEncoder> makeEncoder(const EncoderConfig& config) { return std::make_unique<GridEncoder>(config); }

}  // namespace uabs::env
