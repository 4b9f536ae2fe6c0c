#pragma once
/// \file channel.hpp
/// The air-to-ground channel of Section II-B (Al-Hourani et al., "Optimal LAP altitude
/// for maximum coverage", IEEE WCL 2014): LoS probability from the elevation angle,
/// free-space loss plus an LoS/NLoS excess loss, SNR, coverage.
///
/// Every equation of the paper's Section II-B is a function here:
///   eq. (1) coverage          covered()
///   eq. (5) LoS probability   losProbability()
///   eq. (6) path loss         pathLossDb()
///   eq. (7) SNR               snrDb()
/// AlHouraniChannel puts them together for one link; it is the channel model registered
/// as "al_hourani" (channel_model.hpp), the default and today the only `radio.model`.

#include <array>
#include <optional>
#include <string>

#include "uabs/core/config_fields.hpp"
#include "uabs/core/geometry.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/radio/channel_model.hpp"

namespace uabs::radio {

/// The environment-dependent constants of eq. (5)-(6): a ("alpha" in the paper),
/// b ("beta"), and the mean excess losses eta_LoS, eta_NLoS in dB.
struct Propagation {
  double a = 0.0;
  double b = 0.0;
  double eta_los_db = 0.0;
  double eta_nlos_db = 0.0;
};

/// Al-Hourani's four environments (their Table I, at 2 GHz; the paper reuses them at 30 GHz).
enum class Environment { Suburban, Urban, DenseUrban, HighRise, Custom };

/// a, b, eta_LoS, eta_NLoS of a named environment:
/// suburban 4.88, 0.43, 0.1, 21; urban 9.61, 0.16, 1.0, 20;
/// dense urban 12.08, 0.11, 1.6, 23; high-rise 27.23, 0.08, 2.3, 34.
Propagation preset(Environment env);

/// How the excess loss eta_xi of eq. (6) is chosen for a link at a step.
enum class LosMode {
  Draw,  ///< xi ~ Bernoulli(p_L) drawn per link per step (the paper)
  Mean,  ///< eta = p_L eta_LoS + (1 - p_L) eta_NLoS, deterministic (Al-Hourani's mean loss)
};

/// Link budget and environment (Table I). Frequencies in GHz as in Table I; eq. (6)
/// takes MHz, the conversion is done in one place (pathLossDb's caller).
struct ChannelConfig {
  std::string model = "al_hourani";  ///< the registered channel model (channel_model.hpp)
  Environment environment = Environment::Urban;
  std::optional<double> los_a;        ///< overrides the preset's a
  std::optional<double> los_b;        ///< overrides the preset's b
  std::optional<double> eta_los_db;   ///< overrides the preset's eta_LoS
  std::optional<double> eta_nlos_db;  ///< overrides the preset's eta_NLoS
  LosMode los_mode = LosMode::Draw;
  double carrier_ghz = 30.0;
  double tx_power_dbm = 20.0;
  double tx_gain_db = 0.0;
  double rx_gain_db = 0.0;
  double noise_dbm = -100.0;
  double snr_threshold_db = -10.0;

  /// The constants in force: the preset's, with any override applied.
  Propagation propagation() const;
  /// Fills the four optional constants from the preset (for the resolved config).
  void resolve();

  /// The model must be registered; environment "custom" needs all four constants.
  void validate(const config::Reader& r) const {
    if (findChannelModel(model) == nullptr)
      r.failField("model", "unknown channel model \"" + model + "\" (registered: " + channelModelNames() + ")");
    if (environment != Environment::Custom) return;
    if (!los_a) r.failField("los_a", "required when environment is \"custom\"");
    if (!los_b) r.failField("los_b", "required when environment is \"custom\"");
    if (!eta_los_db) r.failField("eta_los_db", "required when environment is \"custom\"");
    if (!eta_nlos_db) r.failField("eta_nlos_db", "required when environment is \"custom\"");
  }

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("model", model, any(), "channel model by name (src/radio/channel_models.def; al_hourani: Section II-B)");
    v("environment", environment, any(), "Al-Hourani environment preset for a, b, eta_LoS, eta_NLoS");
    v("los_a", los_a, positive(), "a (alpha) of eq. (5); null = the preset's");
    v("los_b", los_b, positive(), "b (beta) of eq. (5) [1/degree]; null = the preset's");
    v("eta_los_db", eta_los_db, nonNegative(), "excess loss in LoS of eq. (6) [dB]; null = the preset's");
    v("eta_nlos_db", eta_nlos_db, nonNegative(), "excess loss in NLoS of eq. (6) [dB]; null = the preset's");
    v("los_mode", los_mode, any(), "draw: LoS drawn per link per step (paper); mean: mean excess loss");
    v("carrier_ghz", carrier_ghz, between(0.001, 300.0), "carrier frequency f_c [GHz] (Table I)");
    v("tx_power_dbm", tx_power_dbm, between(-50.0, 60.0), "GUE transmit power P_tx [dBm] (Table I)");
    v("tx_gain_db", tx_gain_db, between(-50.0, 50.0), "transmit antenna gain G_tx [dB] (Table I)");
    v("rx_gain_db", rx_gain_db, between(-50.0, 50.0), "receive antenna gain G_rx [dB] (Table I)");
    v("noise_dbm", noise_dbm, between(-200.0, 0.0), "noise power at the UABS P_noise [dBm] (Table I)");
    v("snr_threshold_db", snr_threshold_db, between(-100.0, 100.0), "coverage threshold SNR_th [dB] (Table I)");
  }
};

/// Elevation angle theta in degrees of the ray from a ground point at horizontal distance
/// `horizontal_m` to a UABS `altitude_m` above it.
double elevationDeg(double horizontal_m, double altitude_m);

/// eq. (5): p_L = 1 / (1 + a exp(-b (theta - a))), theta in degrees.
double losProbability(const Propagation& p, double elevation_deg);

/// Free-space part of eq. (6): 20 log10(f_c[MHz]) + 20 log10(d[m]) - 27.55 dB.
double freeSpaceLossDb(double carrier_mhz, double distance_m);

/// eq. (6): L = 20 log10(f_c) + 20 log10(d) - 27.55 + eta_xi  [dB], f_c in MHz, d in m.
double pathLossDb(double carrier_mhz, double distance_m, double excess_loss_db);

/// eq. (7): SNR = (P_tx + G_tx + G_rx - L) - P_noise  [dB].
double snrDb(double tx_power_dbm, double tx_gain_db, double rx_gain_db, double path_loss_db, double noise_dbm);

/// eq. (1): the GUE is covered when SNR >= SNR_th.
constexpr bool covered(double snr_db, double threshold_db) noexcept { return snr_db >= threshold_db; }

/// Al-Hourani's channel for one task (the registered model "al_hourani"): a ChannelConfig
/// with its constants resolved. Final, so direct calls need no virtual dispatch.
class AlHouraniChannel final : public ChannelModel {
 public:
  explicit AlHouraniChannel(const ChannelConfig& config);

  std::string_view name() const noexcept override { return "al_hourani"; }

  /// eq. (5)-(7) and (1) for one link; in Draw mode draws the LoS state from `rng` (one
  /// Bernoulli draw), in Mean mode draws nothing.
  LinkSample link(const Vec2& uabs, double altitude_m, const Vec2& gue, Rng& rng) const override;

  /// P(covered) at a horizontal distance, averaged over the LoS draw (exact in both
  /// modes). Used by the greedy reference policy and by the docs' coverage arithmetic.
  double coverageProbability(double horizontal_m, double altitude_m) const override;

  /// maxCoveredDistance() of the smaller excess loss: no link is covered farther away.
  double maxRangeM() const override;

  /// Largest 3-D distance at which a link with excess loss `excess_db` is covered
  /// (solves eq. (1) with eq. (6)-(7) for d).
  double maxCoveredDistance(double excess_db) const;

  const ChannelConfig& config() const noexcept override { return config_; }
  const Propagation& propagation() const noexcept { return prop_; }

 private:
  ChannelConfig config_;
  Propagation prop_;
  double carrier_mhz_;
  double budget_db_;  ///< P_tx + G_tx + G_rx - P_noise - SNR_th: the largest path loss covered
};

/// The name the code used before the seam.
using Channel = AlHouraniChannel;

}  // namespace uabs::radio

template <>
struct uabs::config::EnumNames<uabs::radio::Environment> {
  static constexpr std::array<std::pair<uabs::radio::Environment, const char*>, 5> values{{
      {uabs::radio::Environment::Suburban, "suburban"},
      {uabs::radio::Environment::Urban, "urban"},
      {uabs::radio::Environment::DenseUrban, "dense_urban"},
      {uabs::radio::Environment::HighRise, "high_rise"},
      {uabs::radio::Environment::Custom, "custom"},
  }};
};

template <>
struct uabs::config::EnumNames<uabs::radio::LosMode> {
  static constexpr std::array<std::pair<uabs::radio::LosMode, const char*>, 2> values{{
      {uabs::radio::LosMode::Draw, "draw"},
      {uabs::radio::LosMode::Mean, "mean"},
  }};
};
