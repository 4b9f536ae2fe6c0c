#pragma once
// The toy task of the `toy` preset, built directly (no configuration files).

#include "uabs/env/task.hpp"
#include "uabs/env/state_encoder.hpp"
#include "uabs/env/toy.hpp"

namespace uabs::fixture {

inline env::TaskParams toyTaskParams() {
  env::TaskParams p;
  p.area = {-20.0, 0.0, 20.0, 40.0};
  p.horizon_steps = 60;
  p.c_max = 10;
  p.p_msg = 1.0;
  p.uabs.start = {20.0, 0.0};
  p.uabs.altitude_m = 10.0;
  p.uabs.speed_mps = 1.0;
  p.radio.tx_power_dbm = 0.0;
  p.radio.snr_threshold_db = 16.0;
  return p;
}

inline env::EncoderConfig toyEncoder() {
  env::EncoderConfig e;  // as the toy preset
  e.kind = env::EncoderKind::RelativeGrid;
  e.cells_x = 9;
  e.cells_y = 9;
  return e;
}

}  // namespace uabs::fixture
