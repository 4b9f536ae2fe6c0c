#include <gtest/gtest.h>

#include "uabs/core/config_fields.hpp"

namespace {

using uabs::ConfigError;
using uabs::config::Json;

enum class Color { Red, Green };

struct Inner {
  double speed = 1.0;
  std::vector<int> starts{1, 2};
  template <class V>
  void fields(V& v) {
    v("speed", speed, uabs::config::positive(), "speed");
    v("starts", starts, uabs::config::atLeast(0), "starts");
  }
};

struct Outer {
  int count = 3;
  bool flag = false;
  std::string name = "x";
  Color color = Color::Red;
  std::optional<double> maybe;
  std::array<double, 2> pos{0.0, 0.0};
  Inner inner;
  template <class V>
  void fields(V& v) {
    v("count", count, uabs::config::between(1, 10), "count");
    v("flag", flag);
    v("name", name);
    v("color", color);
    v("maybe", maybe, uabs::config::nonNegative());
    v("pos", pos);
    v("inner", inner);
  }
  template <class R>
  void validate(const R& r) const {
    if (name == "forbidden") r.failField("name", "is forbidden");
  }
};

}  // namespace

template <>
struct uabs::config::EnumNames<Color> {
  static constexpr std::array<std::pair<Color, const char*>, 2> values{{{Color::Red, "red"}, {Color::Green, "green"}}};
};

namespace {

std::string errorOf(const std::string& text) {
  Outer o;
  try {
    uabs::config::readConfig(uabs::config::parseJson(text, "cfg.json"), o, "cfg.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigFields, ReadsEveryKindOfField) {
  Outer o;
  uabs::config::readConfig(Json::parse(R"({"count": 4, "flag": true, "name": "abc", "color": "green",
      "maybe": 2.5, "pos": [1, 2], "inner": {"speed": 3, "starts": [5]}})"),
                           o, "f");
  EXPECT_EQ(o.count, 4);
  EXPECT_TRUE(o.flag);
  EXPECT_EQ(o.name, "abc");
  EXPECT_EQ(o.color, Color::Green);
  ASSERT_TRUE(o.maybe.has_value());
  EXPECT_DOUBLE_EQ(*o.maybe, 2.5);
  EXPECT_DOUBLE_EQ(o.pos[1], 2.0);
  EXPECT_DOUBLE_EQ(o.inner.speed, 3.0);
  EXPECT_EQ(o.inner.starts, std::vector<int>{5});
}

TEST(ConfigFields, AbsentKeysKeepDefaults) {
  Outer o;
  uabs::config::readConfig(Json::parse(R"({"inner": {}})"), o, "f");
  EXPECT_EQ(o.count, 3);
  EXPECT_DOUBLE_EQ(o.inner.speed, 1.0);
}

TEST(ConfigFields, UnknownKeyIsNamedWithItsPathAndFile) {
  const auto e = errorOf(R"({"inner": {"sped": 2}})");
  EXPECT_NE(e.find("cfg.json"), std::string::npos) << e;
  EXPECT_NE(e.find("inner.sped"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(ConfigFields, OutOfRangeValueIsNamed) {
  const auto e = errorOf(R"({"count": 11})");
  EXPECT_NE(e.find("count"), std::string::npos) << e;
  EXPECT_NE(e.find("[1, 10]"), std::string::npos) << e;
  EXPECT_NE(errorOf(R"({"inner": {"speed": 0}})").find("inner.speed"), std::string::npos);
  EXPECT_NE(errorOf(R"({"inner": {"starts": [1, -1]}})").find("inner.starts[1]"), std::string::npos);
  EXPECT_NE(errorOf(R"({"maybe": -1})").find("maybe"), std::string::npos);
}

TEST(ConfigFields, WrongTypesAreNamed) {
  EXPECT_NE(errorOf(R"({"count": "four"})").find("count: expected an integer"), std::string::npos);
  EXPECT_NE(errorOf(R"({"count": 2.5})").find("count: expected an integer"), std::string::npos);
  EXPECT_NE(errorOf(R"({"flag": 1})").find("flag: expected true or false"), std::string::npos);
  EXPECT_NE(errorOf(R"({"pos": [1]})").find("pos: expected an array of 2"), std::string::npos);
  EXPECT_NE(errorOf(R"({"inner": 3})").find("inner: expected a JSON object"), std::string::npos);
  EXPECT_NE(errorOf(R"({"color": "blue"})").find("choose one of: red, green"), std::string::npos);
}

TEST(ConfigFields, ValidateHookAndSyntaxErrorsNameTheFile) {
  EXPECT_NE(errorOf(R"({"name": "forbidden"})").find("name: is forbidden"), std::string::npos);
  const auto e = errorOf(R"({"count": )");
  EXPECT_NE(e.find("cfg.json"), std::string::npos);
  EXPECT_NE(e.find("not valid JSON"), std::string::npos);
}

TEST(ConfigFields, WriteThenReadGivesTheSameStruct) {
  Outer o;
  o.count = 7;
  o.color = Color::Green;
  o.maybe = 1.25;
  o.inner.starts = {9, 8, 7};
  const Json j = uabs::config::toJson(o);
  Outer back;
  uabs::config::readConfig(j, back, "round-trip");
  EXPECT_EQ(uabs::config::toJson(back), j);
  EXPECT_EQ(j["color"], "green");
  EXPECT_TRUE(uabs::config::toJson(Outer{})["maybe"].is_null());
}

TEST(ConfigFields, DescribeListsEveryLeafField) {
  const auto rows = uabs::config::describe<Outer>();
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_EQ(rows[6].key, "inner.speed");
  EXPECT_EQ(rows[6].allowed, "> 0");
  EXPECT_EQ(rows[0].allowed, "in [1, 10]");
}

}  // namespace
