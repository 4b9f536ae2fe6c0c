#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "uabs/core/rng.hpp"
#include "uabs/env/state_encoder.hpp"

namespace {

using namespace uabs::env;
using uabs::traffic::GroundVehicle;
using uabs::traffic::VehicleFrame;

Observation obs(const VehicleFrame& frame, const uabs::Area& area, uabs::Vec2 uabs_pos) {
  Observation o;
  o.t = 3;
  o.horizon = 10;
  o.uabs = uabs_pos;
  o.vehicles = &frame;
  o.area = &area;
  return o;
}

TEST(GridEncoder, CountsVehiclesPerCellWithLog1p) {
  const uabs::Area area{0.0, 0.0, 40.0, 40.0};
  EncoderConfig c;
  c.kind = EncoderKind::OccupancyGrid;
  c.cells_x = 4;
  c.cells_y = 2;
  GridEncoder enc(c);
  ASSERT_EQ(enc.dim(), 4 * 2 + 2);
  const VehicleFrame frame{{0, {1.0, 1.0}}, {1, {2.0, 3.0}}, {2, {39.0, 39.0}}, {3, {50.0, -5.0}}};
  Eigen::VectorXd x(enc.dim());
  enc.encode(obs(frame, area, {20.0, 0.0}), x);
  EXPECT_NEAR(x[0], std::log(3.0), 1e-12);  // two vehicles in the south-west cell
  EXPECT_NEAR(x[7], std::log(2.0), 1e-12);  // one in the north-east cell
  EXPECT_NEAR(x[3], std::log(2.0), 1e-12);  // outside the area: nearest border cell (south-east)
  EXPECT_DOUBLE_EQ(x[8], 0.0);              // UABS x = 20 -> 0 in [-1, 1]
  EXPECT_DOUBLE_EQ(x[9], -1.0);             // UABS y = 0 -> -1
}

TEST(GridEncoder, InvariantToVehicleOrderAndIds) {
  const uabs::Area area{0.0, 0.0, 1500.0, 900.0};
  uabs::Rng rng(4);
  VehicleFrame frame;
  for (std::uint32_t g = 0; g < 25; ++g) frame.push_back({g, {rng.uniform(0, 1500), rng.uniform(0, 900)}});
  for (EncoderKind kind : {EncoderKind::OccupancyGrid, EncoderKind::RelativeGrid}) {
    EncoderConfig c;
    c.kind = kind;
    c.cells_x = 10;
    c.cells_y = 6;
    c.time_fraction = true;
    GridEncoder enc(c);
    Eigen::VectorXd a(enc.dim()), b(enc.dim());
    enc.encode(obs(frame, area, {700.0, 300.0}), a);
    VehicleFrame shuffled = frame;
    std::reverse(shuffled.begin(), shuffled.end());
    for (auto& v : shuffled) v.id += 100;
    enc.encode(obs(shuffled, area, {700.0, 300.0}), b);
    EXPECT_EQ(a, b);
    EXPECT_NEAR(a.head(60).array().exp().sum() - 60.0, 25.0, 1e-9);  // every vehicle counted once
    EXPECT_DOUBLE_EQ(a[a.size() - 1], 0.3);
  }
}

TEST(GridEncoder, RelativeGridFollowsTheUabs) {
  const uabs::Area area{0.0, 0.0, 100.0, 100.0};
  EncoderConfig c;
  c.kind = EncoderKind::RelativeGrid;
  c.cells_x = 5;
  c.cells_y = 5;
  c.uabs_position = false;
  GridEncoder enc(c);
  Eigen::VectorXd a(enc.dim()), b(enc.dim());
  // Same displacement vehicle - UABS at two places: same features.
  const VehicleFrame f1{{0, {30.0, 40.0}}}, f2{{0, {80.0, 90.0}}};
  enc.encode(obs(f1, area, {10.0, 20.0}), a);
  enc.encode(obs(f2, area, {60.0, 70.0}), b);
  EXPECT_EQ(a, b);
  // A vehicle right under the UABS lands in the centre cell.
  const VehicleFrame f3{{0, {50.0, 50.0}}};
  enc.encode(obs(f3, area, {50.0, 50.0}), a);
  EXPECT_NEAR(a[2 * 5 + 2], std::log(2.0), 1e-12);
}

TEST(GridEncoder, UabsCellIsOneHot) {
  const uabs::Area area{0.0, 0.0, 40.0, 40.0};
  EncoderConfig c;
  c.kind = EncoderKind::OccupancyGrid;
  c.cells_x = 4;
  c.cells_y = 4;
  c.uabs_position = false;
  c.uabs_cell = true;
  GridEncoder enc(c);
  const VehicleFrame none;
  Eigen::VectorXd x(enc.dim());
  enc.encode(obs(none, area, {25.0, 35.0}), x);
  EXPECT_DOUBLE_EQ(x.tail(16).sum(), 1.0);
  EXPECT_DOUBLE_EQ(x[16 + 3 * 4 + 2], 1.0);
}

TEST(PositionsEncoder, SizeBoundsAndPresenceFlags) {
  const uabs::Area area{0.0, 0.0, 1500.0, 900.0};
  EncoderConfig c;
  c.kind = EncoderKind::Positions;
  c.max_users = 30;
  c.time_fraction = true;
  const auto enc = makeEncoder(c);
  ASSERT_EQ(enc->dim(), 3 * 30 + 2 + 1);
  uabs::Rng rng(7);
  VehicleFrame frame;
  for (std::uint32_t g = 0; g < 12; ++g) frame.push_back({g, {rng.uniform(0, 1500), rng.uniform(0, 900)}});
  frame.push_back({12, {5000.0, -3000.0}});  // outside the area: clamped to its border, and farthest
  Eigen::VectorXd x(enc->dim());
  enc->encode(obs(frame, area, {750.0, 0.0}), x);
  EXPECT_TRUE((x.array() >= -1.0).all() && (x.array() <= 1.0).all());
  for (int g = 0; g < 30; ++g) {
    EXPECT_DOUBLE_EQ(x[3 * g + 2], g < 13 ? 1.0 : 0.0) << g;
    if (g >= 13) {
      EXPECT_DOUBLE_EQ(x[3 * g], 0.0);
      EXPECT_DOUBLE_EQ(x[3 * g + 1], 0.0);
    }
  }
  EXPECT_DOUBLE_EQ(x[3 * 12], 1.0);
  EXPECT_DOUBLE_EQ(x[3 * 12 + 1], -1.0);
  EXPECT_DOUBLE_EQ(x[90], 0.0);   // UABS x = 750 -> 0
  EXPECT_DOUBLE_EQ(x[91], -1.0);  // UABS y = 0 -> -1
  EXPECT_DOUBLE_EQ(x[92], 0.3);
  // Nearest first.
  double last = -1.0;
  for (int g = 0; g < 12; ++g) {
    const double dx = (x[3 * g] + 1.0) * 750.0 - 750.0, dy = (x[3 * g + 1] + 1.0) * 450.0;
    const double d = std::hypot(dx, dy);
    EXPECT_GE(d, last - 1e-9);
    last = d;
  }
}

TEST(PositionsEncoder, ScalesToTheAreaNearestFirst) {
  const uabs::Area area{0.0, 0.0, 40.0, 20.0};
  EncoderConfig c;
  c.kind = EncoderKind::Positions;
  c.max_users = 3;
  c.uabs_position = false;
  PositionsEncoder enc(c);
  ASSERT_EQ(enc.dim(), 9);
  const VehicleFrame frame{{5, {40.0, 20.0}}, {9, {20.0, 10.0}}};
  Eigen::VectorXd x(enc.dim());
  enc.encode(obs(frame, area, {0.0, 0.0}), x);
  const Eigen::VectorXd want = (Eigen::VectorXd(9) << 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0).finished();
  EXPECT_EQ(x, want);
}

TEST(PositionsEncoder, InvariantToVehicleOrderAndIds) {
  const uabs::Area area{0.0, 0.0, 1500.0, 900.0};
  uabs::Rng rng(4);
  VehicleFrame frame;
  for (std::uint32_t g = 0; g < 25; ++g) frame.push_back({g, {rng.uniform(0, 1500), rng.uniform(0, 900)}});
  // Ties: two GUEs at the same distance from the UABS, mirrored about it, and two at one spot.
  frame.push_back({25, {600.0, 300.0}});
  frame.push_back({26, {800.0, 300.0}});
  frame.push_back({27, {700.0, 420.0}});
  frame.push_back({28, {700.0, 420.0}});
  for (int max_users : {10, 30, 40}) {
    EncoderConfig c;
    c.kind = EncoderKind::Positions;
    c.max_users = max_users;
    PositionsEncoder enc(c);
    Eigen::VectorXd a(enc.dim()), b(enc.dim());
    enc.encode(obs(frame, area, {700.0, 300.0}), a);
    VehicleFrame shuffled = frame;
    std::reverse(shuffled.begin(), shuffled.end());
    std::swap(shuffled[3], shuffled[17]);
    for (auto& v : shuffled) v.id = 1000 - v.id;  // ids renumbered, their order reversed
    enc.encode(obs(shuffled, area, {700.0, 300.0}), b);
    EXPECT_EQ(a, b) << max_users;
  }
}

TEST(PositionsEncoder, DropsTheFarthestBeyondMaxUsers) {
  const uabs::Area area{0.0, 0.0, 100.0, 100.0};
  EncoderConfig c;
  c.kind = EncoderKind::Positions;
  c.max_users = 2;
  PositionsEncoder enc(c);
  ASSERT_EQ(enc.dim(), 3 * 2 + 2);
  const VehicleFrame frame{{0, {90.0, 90.0}}, {1, {55.0, 50.0}}, {2, {10.0, 10.0}}, {3, {50.0, 40.0}}};
  Eigen::VectorXd x(enc.dim());
  enc.encode(obs(frame, area, {50.0, 50.0}), x);
  EXPECT_NEAR(x[0], 0.1, 1e-12);  // id 1, 5 m away
  EXPECT_NEAR(x[1], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(x[2], 1.0);
  EXPECT_NEAR(x[3], 0.0, 1e-12);  // id 3, 10 m away
  EXPECT_NEAR(x[4], -0.2, 1e-12);
  EXPECT_DOUBLE_EQ(x[5], 1.0);
  EXPECT_DOUBLE_EQ(x[6], 0.0);  // UABS at the centre
  EXPECT_DOUBLE_EQ(x[7], 0.0);
}

}  // namespace
