#include "uabs/radio/channel.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "uabs/core/error.hpp"

namespace uabs::radio {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
}  // namespace

Propagation preset(Environment env) {
  switch (env) {
    case Environment::Suburban: return {4.88, 0.43, 0.1, 21.0};
    case Environment::Urban: return {9.61, 0.16, 1.0, 20.0};
    case Environment::DenseUrban: return {12.08, 0.11, 1.6, 23.0};
    case Environment::HighRise: return {27.23, 0.08, 2.3, 34.0};
    case Environment::Custom: break;
  }
  return {};
}

Propagation ChannelConfig::propagation() const {
  Propagation p = preset(environment);
  if (environment == Environment::Custom && !(los_a && los_b && eta_los_db && eta_nlos_db))
    throw ConfigError("", "radio", "environment \"custom\" needs los_a, los_b, eta_los_db and eta_nlos_db");
  if (los_a) p.a = *los_a;
  if (los_b) p.b = *los_b;
  if (eta_los_db) p.eta_los_db = *eta_los_db;
  if (eta_nlos_db) p.eta_nlos_db = *eta_nlos_db;
  return p;
}

void ChannelConfig::resolve() {
  const Propagation p = propagation();
  los_a = p.a;
  los_b = p.b;
  eta_los_db = p.eta_los_db;
  eta_nlos_db = p.eta_nlos_db;
}

double elevationDeg(double horizontal_m, double altitude_m) { return std::atan2(altitude_m, horizontal_m) * kRadToDeg; }

// eq. (5)
double losProbability(const Propagation& p, double elevation_deg) {
  return 1.0 / (1.0 + p.a * std::exp(-p.b * (elevation_deg - p.a)));
}

double freeSpaceLossDb(double carrier_mhz, double distance_m) {
  return 20.0 * std::log10(carrier_mhz) + 20.0 * std::log10(distance_m) - 27.55;
}

// eq. (6)
double pathLossDb(double carrier_mhz, double distance_m, double excess_loss_db) {
  return freeSpaceLossDb(carrier_mhz, distance_m) + excess_loss_db;
}

// eq. (7)
double snrDb(double tx_power_dbm, double tx_gain_db, double rx_gain_db, double path_loss_db, double noise_dbm) {
  return (tx_power_dbm + tx_gain_db + rx_gain_db - path_loss_db) - noise_dbm;
}

AlHouraniChannel::AlHouraniChannel(const ChannelConfig& config)
    : config_(config),
      prop_(config.propagation()),
      carrier_mhz_(config.carrier_ghz * 1000.0),
      budget_db_(config.tx_power_dbm + config.tx_gain_db + config.rx_gain_db - config.noise_dbm - config.snr_threshold_db) {
  config_.resolve();
}

// eq. (5)-(7), then eq. (1)
LinkSample AlHouraniChannel::link(const Vec2& uabs, double altitude_m, const Vec2& gue, Rng& rng) const {
  LinkSample s;
  s.horizontal_m = (uabs - gue).norm();
  s.distance_m = std::hypot(s.horizontal_m, altitude_m);
  s.elevation_deg = elevationDeg(s.horizontal_m, altitude_m);
  s.p_los = losProbability(prop_, s.elevation_deg);
  double excess = 0.0;
  if (config_.los_mode == LosMode::Draw) {
    s.los = rng.bernoulli(s.p_los);
    excess = s.los ? prop_.eta_los_db : prop_.eta_nlos_db;
  } else {
    s.los = s.p_los >= 0.5;
    excess = s.p_los * prop_.eta_los_db + (1.0 - s.p_los) * prop_.eta_nlos_db;
  }
  s.path_loss_db = pathLossDb(carrier_mhz_, s.distance_m, excess);
  s.snr_db = snrDb(config_.tx_power_dbm, config_.tx_gain_db, config_.rx_gain_db, s.path_loss_db, config_.noise_dbm);
  s.covered = covered(s.snr_db, config_.snr_threshold_db);
  return s;
}

double AlHouraniChannel::coverageProbability(double horizontal_m, double altitude_m) const {
  const double d = std::hypot(horizontal_m, altitude_m);
  const double fspl = freeSpaceLossDb(carrier_mhz_, d);
  const double p = losProbability(prop_, elevationDeg(horizontal_m, altitude_m));
  if (config_.los_mode == LosMode::Mean) {
    const double excess = p * prop_.eta_los_db + (1.0 - p) * prop_.eta_nlos_db;
    return fspl + excess <= budget_db_ ? 1.0 : 0.0;
  }
  const double los = fspl + prop_.eta_los_db <= budget_db_ ? 1.0 : 0.0;
  const double nlos = fspl + prop_.eta_nlos_db <= budget_db_ ? 1.0 : 0.0;
  return p * los + (1.0 - p) * nlos;
}

double AlHouraniChannel::maxCoveredDistance(double excess_db) const {
  // 20 log10(d) <= budget - 20 log10(f_c) + 27.55 - eta
  const double exponent = (budget_db_ - 20.0 * std::log10(carrier_mhz_) + 27.55 - excess_db) / 20.0;
  return std::pow(10.0, exponent);
}

double AlHouraniChannel::maxRangeM() const {
  return maxCoveredDistance(std::min(prop_.eta_los_db, prop_.eta_nlos_db));
}

// The registration of channel_models.def.
ChannelModelInfo alHouraniModel() {
  return {"al_hourani", "Al-Hourani's LoS probability and LoS/NLoS excess loss (Section II-B, eq. (5)-(7))",
          [](const ChannelConfig& c) -> std::unique_ptr<ChannelModel> { return std::make_unique<AlHouraniChannel>(c); }};
}

}  // namespace uabs::radio
