#include <gtest/gtest.h>

#include <cmath>

#include "uabs/radio/channel.hpp"

namespace {

using namespace uabs::radio;

// Hand-computed reference: UABS 100 m above a GUE at 100 m horizontal distance, so
// theta = 45 deg and d = 141.4214 m; f_c = 30 GHz = 30000 MHz.
//   free-space part of eq. (6): 20 log10(30000) + 20 log10(141.4214) - 27.55
//                             = 89.5424 + 43.0103 - 27.55 = 105.0027 dB
//   eq. (7) with P_tx = 20 dBm, gains 0 dB, noise -100 dBm: SNR = 120 - L.
struct Reference {
  Environment env;
  double p_los;        // eq. (5) at 45 deg
  double loss_los_db;  // eq. (6) with eta_LoS
  double loss_nlos_db; // eq. (6) with eta_NLoS
};

const Reference kReferences[] = {
    // suburban: 1 / (1 + 4.88 exp(-0.43 (45 - 4.88)))
    {Environment::Suburban, 0.9999998429, 105.102725, 126.002725},
    // urban: 1 / (1 + 9.61 exp(-0.16 (45 - 9.61))) = 1 / (1 + 9.61 * 0.003469)
    {Environment::Urban, 0.9676918999, 106.002725, 125.002725},
    // dense urban: 1 / (1 + 12.08 exp(-0.11 (45 - 12.08)))
    {Environment::DenseUrban, 0.7557740819, 106.602725, 128.002725},
    // high-rise: 1 / (1 + 27.23 exp(-0.08 (45 - 27.23)))
    {Environment::HighRise, 0.1320768405, 107.302725, 139.002725},
};

TEST(Channel, PresetConstantsAreAlHouranis) {
  const Propagation u = preset(Environment::Urban);
  EXPECT_DOUBLE_EQ(u.a, 9.61);
  EXPECT_DOUBLE_EQ(u.b, 0.16);
  EXPECT_DOUBLE_EQ(u.eta_los_db, 1.0);
  EXPECT_DOUBLE_EQ(u.eta_nlos_db, 20.0);
  const Propagation h = preset(Environment::HighRise);
  EXPECT_DOUBLE_EQ(h.a, 27.23);
  EXPECT_DOUBLE_EQ(h.eta_nlos_db, 34.0);
}

TEST(Channel, ElevationAndFreeSpaceLossByHand) {
  EXPECT_NEAR(elevationDeg(100.0, 100.0), 45.0, 1e-12);
  EXPECT_NEAR(elevationDeg(0.0, 50.0), 90.0, 1e-12);
  // 30 GHz at 1 m: 20 log10(30000) - 27.55 = 61.9924 dB
  EXPECT_NEAR(freeSpaceLossDb(30000.0, 1.0), 61.992425, 1e-6);
  // 2 GHz at 1 km: 66.0206 + 60 - 27.55 = 98.4706 dB
  EXPECT_NEAR(freeSpaceLossDb(2000.0, 1000.0), 98.470600, 1e-6);
}

TEST(Channel, EveryPresetMatchesHandComputedValues) {
  for (const auto& ref : kReferences) {
    const Propagation p = preset(ref.env);
    SCOPED_TRACE(uabs::config::enumName(ref.env));
    EXPECT_NEAR(losProbability(p, 45.0), ref.p_los, 1e-9);
    EXPECT_NEAR(pathLossDb(30000.0, std::hypot(100.0, 100.0), p.eta_los_db), ref.loss_los_db, 1e-6);
    EXPECT_NEAR(pathLossDb(30000.0, std::hypot(100.0, 100.0), p.eta_nlos_db), ref.loss_nlos_db, 1e-6);
    EXPECT_NEAR(snrDb(20.0, 0.0, 0.0, ref.loss_los_db, -100.0), 120.0 - ref.loss_los_db, 1e-12);
  }
}

TEST(Channel, SnrAddsGainsAndSubtractsNoise) {
  EXPECT_DOUBLE_EQ(snrDb(20.0, 3.0, 2.0, 100.0, -90.0), 15.0);
  EXPECT_TRUE(covered(-10.0, -10.0));
  EXPECT_FALSE(covered(-10.0001, -10.0));
}

TEST(Channel, LosProbabilityRisesWithElevation) {
  for (Environment e : {Environment::Suburban, Environment::Urban, Environment::DenseUrban, Environment::HighRise}) {
    double prev = 0.0;
    for (double theta = 0.0; theta <= 90.0; theta += 1.0) {
      const double p = losProbability(preset(e), theta);
      EXPECT_GT(p, prev);
      EXPECT_LT(p, 1.0);
      prev = p;
    }
  }
}

TEST(Channel, LinkInMeanModeUsesTheMeanExcessLoss) {
  ChannelConfig c;
  c.los_mode = LosMode::Mean;
  c.tx_power_dbm = 20.0;
  const Channel ch(c);
  uabs::Rng rng(1);
  const LinkSample s = ch.link({0.0, 0.0}, 100.0, {100.0, 0.0}, rng);
  // urban: 105.002725 + 0.9676919 * 1 + 0.0323081 * 20 = 106.616579 dB
  EXPECT_NEAR(s.path_loss_db, 106.616579, 1e-6);
  EXPECT_NEAR(s.snr_db, 120.0 - 106.616579, 1e-6);
  EXPECT_NEAR(s.elevation_deg, 45.0, 1e-12);
  EXPECT_TRUE(s.covered);
}

TEST(Channel, LosDrawFrequencyMatchesEquationFive) {
  ChannelConfig c;
  c.environment = Environment::DenseUrban;
  const Channel ch(c);
  uabs::Rng rng(3);
  const int n = 100000;
  int los = 0;
  for (int k = 0; k < n; ++k) los += ch.link({0.0, 0.0}, 100.0, {100.0, 0.0}, rng).los ? 1 : 0;
  const double p = 0.7557740819;
  EXPECT_NEAR(los / static_cast<double>(n), p, 5.0 * std::sqrt(p * (1 - p) / n));
}

TEST(Channel, MaxCoveredDistanceSolvesTheThreshold) {
  ChannelConfig c;  // urban preset, P_tx 20 dBm, noise -100 dBm, SNR_th -10 dB, 30 GHz
  const Channel ch(c);
  // LoS: 20 log10 d <= 130 - 89.5424 + 27.55 - 1 = 67.0076 -> d = 10^3.35038 = 2240.7 m
  EXPECT_NEAR(ch.maxCoveredDistance(1.0), 2240.7, 0.1);
  // NLoS: 20 log10 d <= 48.0076 -> d = 10^2.40038 = 251.41 m
  EXPECT_NEAR(ch.maxCoveredDistance(20.0), 251.41, 0.01);
  const double d = ch.maxCoveredDistance(20.0);
  const double snr = snrDb(20.0, 0.0, 0.0, pathLossDb(30000.0, d, 20.0), -100.0);
  EXPECT_NEAR(snr, -10.0, 1e-9);
}

TEST(Channel, CoverageProbabilityMatchesMonteCarlo) {
  ChannelConfig c;
  const Channel ch(c);
  uabs::Rng rng(11);
  for (double r : {100.0, 300.0, 600.0, 1500.0}) {
    const int n = 40000;
    int hits = 0;
    for (int k = 0; k < n; ++k) hits += ch.link({0.0, 0.0}, 100.0, {r, 0.0}, rng).covered ? 1 : 0;
    const double p = ch.coverageProbability(r, 100.0);
    EXPECT_NEAR(hits / static_cast<double>(n), p, 5.0 * std::sqrt(p * (1 - p) / n) + 1e-9) << "r=" << r;
  }
  // Inside the NLoS radius everything is covered, far away only LoS links are.
  EXPECT_DOUBLE_EQ(ch.coverageProbability(100.0, 100.0), 1.0);
  EXPECT_LT(ch.coverageProbability(600.0, 100.0), 0.2);
}

TEST(Channel, CustomEnvironmentNeedsAllConstants) {
  ChannelConfig c;
  c.environment = Environment::Custom;
  c.los_a = 5.0;
  EXPECT_THROW(c.propagation(), uabs::ConfigError);
  c.los_b = 0.2;
  c.eta_los_db = 0.5;
  c.eta_nlos_db = 25.0;
  EXPECT_DOUBLE_EQ(c.propagation().eta_nlos_db, 25.0);
}

TEST(Channel, ConfigRejectsOutOfRangeAndUnknownKeys) {
  ChannelConfig c;
  auto err = [&](const char* text) -> std::string {
    try {
      uabs::config::readConfig(uabs::config::Json::parse(text), c, "radio.json", "radio");
    } catch (const uabs::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(err(R"({"carrier_ghz": -1})").find("radio.carrier_ghz"), std::string::npos);
  EXPECT_NE(err(R"({"snr_th": 3})").find("radio.snr_th: unknown key"), std::string::npos);
  EXPECT_NE(err(R"({"environment": "custom", "los_a": 1})").find("radio.los_b"), std::string::npos);
  EXPECT_NE(err(R"({"environment": "rural"})").find("suburban, urban"), std::string::npos);
}

}  // namespace
