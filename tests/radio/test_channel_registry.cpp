// The channel-model seam: radio.model names a registered model; Al-Hourani is "al_hourani".

#include <gtest/gtest.h>

#include "uabs/core/error.hpp"
#include "uabs/radio/channel.hpp"
#include "uabs/radio/channel_model.hpp"

namespace {

using namespace uabs::radio;

TEST(ChannelRegistry, AlHouraniIsTheDefaultModel) {
  ASSERT_NE(findChannelModel("al_hourani"), nullptr);
  EXPECT_EQ(ChannelConfig{}.model, "al_hourani");
  EXPECT_NE(channelModelNames().find("al_hourani"), std::string::npos);
  ChannelConfig c;
  c.environment = Environment::DenseUrban;
  const auto model = makeChannelModel(c);
  EXPECT_EQ(model->name(), "al_hourani");
  ASSERT_NE(dynamic_cast<const AlHouraniChannel*>(model.get()), nullptr);
  // The model behind the interface computes what Al-Hourani's channel computes, draw for draw.
  const AlHouraniChannel direct(c);
  uabs::Rng r1(7), r2(7);
  for (double x : {0.0, 80.0, 300.0, 700.0}) {
    const LinkSample a = model->link({0.0, 0.0}, 100.0, {x, 10.0}, r1);
    const LinkSample b = direct.link({0.0, 0.0}, 100.0, {x, 10.0}, r2);
    EXPECT_EQ(a.snr_db, b.snr_db);
    EXPECT_EQ(a.los, b.los);
    EXPECT_EQ(a.covered, b.covered);
    EXPECT_EQ(model->coverageProbability(x, 100.0), direct.coverageProbability(x, 100.0));
  }
  EXPECT_EQ(model->config().eta_nlos_db, 23.0);  // resolved from the preset
}

TEST(ChannelRegistry, MaxRangeBoundsCoverage) {
  const AlHouraniChannel ch(ChannelConfig{});
  // The smaller excess loss (LoS, 1 dB) reaches farthest: 2240.7 m (test_channel.cpp).
  EXPECT_DOUBLE_EQ(ch.maxRangeM(), ch.maxCoveredDistance(1.0));
  const double d = ch.maxRangeM();
  EXPECT_EQ(ch.coverageProbability(std::sqrt(d * d - 100.0 * 100.0) * 1.001, 100.0), 0.0);
  EXPECT_GT(ch.coverageProbability(std::sqrt(d * d - 100.0 * 100.0) * 0.999, 100.0), 0.0);
}

TEST(ChannelRegistry, UnknownModelFailsClearly) {
  EXPECT_EQ(findChannelModel("two_ray"), nullptr);
  ChannelConfig c;
  c.model = "two_ray";
  try {
    (void)makeChannelModel(c);
    FAIL() << "an unknown model was made";
  } catch (const uabs::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("radio.model"), std::string::npos) << what;
    EXPECT_NE(what.find("unknown channel model \"two_ray\""), std::string::npos) << what;
    EXPECT_NE(what.find("al_hourani"), std::string::npos) << what;
  }
  // Reading a configuration rejects it at its key.
  ChannelConfig read;
  try {
    uabs::config::readConfig(uabs::config::Json::parse(R"({"model": "two_ray"})"), read, "task.json", "task.radio");
    FAIL() << "an unknown model was accepted";
  } catch (const uabs::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("task.radio.model"), std::string::npos) << what;
    EXPECT_NE(what.find("registered: al_hourani"), std::string::npos) << what;
  }
  uabs::config::readConfig(uabs::config::Json::parse(R"({"model": "al_hourani"})"), read, "task.json", "task.radio");
  EXPECT_EQ(read.model, "al_hourani");
}

}  // namespace
