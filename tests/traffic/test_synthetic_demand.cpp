// Synthetic demand (SUMO-free: a grid net and a breadth-first router) and its JSON,
// and the penetration-rate selection.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <queue>
#include <sstream>
#include <set>

#include "uabs/core/binary_io.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/traffic/corridors.hpp"
#include "uabs/traffic/penetration.hpp"
#include "uabs/traffic/synthetic_demand.hpp"

namespace uabs::traffic {
namespace {

/// A 6 x 4 grid of junctions 100 m apart with two-way streets; edge "x1y1_x2y2".
struct Grid {
  NetInfo net;
  std::map<std::string, std::vector<std::string>> next;  // edge -> edges leaving its end
  Grid() {
    net.source = "grid.net.xml";
    net.boundary = {0, 0, 500, 300};
    auto id = [](int x, int y, int u, int v) {
      return std::to_string(x) + std::to_string(y) + "_" + std::to_string(u) + std::to_string(v);
    };
    std::map<std::pair<int, int>, std::vector<std::string>> out;
    for (int x = 0; x < 6; ++x)
      for (int y = 0; y < 4; ++y)
        for (const auto& [dx, dy] : std::vector<std::pair<int, int>>{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const int u = x + dx, v = y + dy;
          if (u < 0 || u > 5 || v < 0 || v > 3) continue;
          NetEdge e{id(x, y, u, v), 100.0, Vec2(100 * x, 100 * y), Vec2(100 * u, 100 * v), true};
          net.edges.push_back(e);
          out[{x, y}].push_back(e.id);
        }
    for (const auto& e : net.edges) {
      const int u = e.id[3] - '0', v = e.id[4] - '0';
      next[e.id] = out[{u, v}];
    }
  }
  RouteFound route(const std::string& from, const std::string& to) const {
    std::map<std::string, std::string> prev{{from, ""}};
    std::queue<std::string> q;
    q.push(from);
    while (!q.empty()) {
      const auto e = q.front();
      q.pop();
      if (e == to) break;
      for (const auto& n : next.at(e))
        if (prev.emplace(n, e).second) q.push(n);
    }
    RouteFound r;
    if (prev.count(to) == 0) return r;
    for (std::string e = to; !e.empty(); e = prev[e]) r.edges.insert(r.edges.begin(), e);
    r.length_m = 100.0 * static_cast<double>(r.edges.size());
    return r;
  }
  Router router() const {
    return [this](const std::string& a, const std::string& b) { return route(a, b); };
  }
};

TEST(SyntheticDemand, DrawsThePaperTaskDistribution) {
  const Grid g;
  const SyntheticDemandConfig cfg;
  const auto tasks = generateSyntheticTasks(g.net, g.router(), cfg, 50, 99);
  ASSERT_EQ(tasks.size(), 50u);
  std::set<std::size_t> sizes;
  double speed_sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const auto& t = tasks[i];
    EXPECT_EQ(t.index, static_cast<int>(i));
    const auto G = t.demand.vehicles.size();
    EXPECT_GE(G, 15u);
    EXPECT_LE(G, 30u);
    sizes.insert(G);
    EXPECT_TRUE(t.area.contains(t.uabsStart()));
    std::set<std::string> ids;
    for (const auto& v : t.demand.vehicles) {
      EXPECT_TRUE(ids.insert(v.id).second);
      EXPECT_EQ(v.edges.front(), v.from);
      EXPECT_EQ(v.edges.back(), v.to);
      EXPECT_GE(100.0 * static_cast<double>(v.edges.size()), cfg.min_route_length_m);
      EXPECT_GE(v.depart_s, 1.0);
      EXPECT_LE(v.depart_s, 60.0);
      EXPECT_EQ(v.depart_s, std::floor(v.depart_s)) << "t_g is a step";
      speed_sum += v.max_speed_mps;
      ++n;
    }
  }
  EXPECT_GT(sizes.size(), 8u) << "G varies over tasks";
  EXPECT_NEAR(speed_sum / static_cast<double>(n), 10.0, 0.2) << "v_g around 10 m/s";
  // Deterministic: the same seed gives the same stream; task i only depends on (seed, i).
  EXPECT_EQ(tasksToJson(tasks).dump(), tasksToJson(generateSyntheticTasks(g.net, g.router(), cfg, 50, 99)).dump());
  EXPECT_EQ(config::toJson(tasks[3]).dump(),
            config::toJson(generateSyntheticTask(g.net, g.router(), cfg, deriveSeed(99, 3), 3)).dump());
}

TEST(SyntheticDemand, RespectsTheOperatingArea) {
  const Grid g;
  SyntheticDemandConfig cfg;
  cfg.area = Area{0, 0, 300, 200};
  cfg.min_route_length_m = 200;
  const auto t = generateSyntheticTask(g.net, g.router(), cfg, 1, 0);
  for (const auto& v : t.demand.vehicles)
    for (const auto& e : v.edges) {
      const int x1 = e[0] - '0', y1 = e[1] - '0', x2 = e[3] - '0', y2 = e[4] - '0';
      EXPECT_TRUE(x1 <= 3 && x2 <= 3 && y1 <= 2 && y2 <= 2) << v.id << " uses " << e;
    }
  EXPECT_TRUE(cfg.area->contains(t.uabsStart()));
  // An area without roads is an error naming the net.
  cfg.area = Area{1000, 1000, 2000, 2000};
  try {
    generateSyntheticTask(g.net, g.router(), cfg, 1, 4);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("grid.net.xml: synthetic task 4"), std::string::npos) << e.what();
  }
  // Routes that cannot be as long as asked for.
  cfg.area.reset();
  cfg.min_route_length_m = 5000;
  cfg.max_tries = 50;
  EXPECT_THROW(generateSyntheticTask(g.net, g.router(), cfg, 1, 0), Error);
}

TEST(SyntheticDemand, JsonRoundTripAndErrorsNameTheField) {
  const Grid g;
  const auto tasks = generateSyntheticTasks(g.net, g.router(), SyntheticDemandConfig{}, 3, 5);
  const auto j = tasksToJson(tasks);
  const auto back = tasksFromJson(j, "tasks.json");
  EXPECT_EQ(tasksToJson(back).dump(), j.dump());

  auto expectError = [](const std::string& text, const std::string& needle) {
    try {
      demandFromJson(config::parseJson(text, "task.json"), "task.json", "traffic.demand");
      ADD_FAILURE() << "expected " << needle;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError(R"({"vehicles": [{"id": "a", "from": "e1", "to": "e2", "max_speed_mps": -1}]})",
              "task.json: traffic.demand.vehicles[0].max_speed_mps: must be > 0");
  expectError(R"({"vehicles": [{"id": "a", "from": "e1", "to": "e2", "colour": "red"}]})",
              "traffic.demand.vehicles[0].colour: unknown key");
  expectError(R"({"vehicles": [{"id": "a"}]})", "traffic.demand.vehicles[0].edges: give `edges`, or both `from` and `to`");
  expectError(R"({"vehicles": [{"id": "a", "edges": ["e1", "e2"], "from": "e9"}]})", "vehicles[0].from");
  expectError(R"({"vehicles": [{"id": "a", "from": "x", "to": "y"}, {"id": "a", "from": "x", "to": "y"}]})",
              "vehicle id \"a\" appears twice");
  expectError(R"({"vehicles": [{"id": "a", "from": "x", "to": "y", "depart_s": "soon"}]})", "depart_s: expected a number");
  const auto ok = demandFromJson(config::parseJson(R"({"vehicles": [{"id": "a", "from": "x", "to": "y"}]})", "t"), "t");
  EXPECT_EQ(ok.vehicles.at(0).max_speed_mps, 10.0);
  EXPECT_TRUE(ok.vehicles.at(0).edges.empty());
}

TEST(SyntheticDemand, DefaultTasksFileIsTheOneBeforeCorridors) {
  // The bytes of the tasks file the generator wrote before the corridor option existed
  // (commit 440c9ed, this grid, 50 tasks from seed 99): corridors = 0 must not change them.
  const Grid g;
  const SyntheticDemandConfig cfg;
  EXPECT_EQ(cfg.corridors, 0);
  const auto file = std::filesystem::temp_directory_path() / "uabs_test_default_tasks.json";
  writeTasksFile(file.string(), generateSyntheticTasks(g.net, g.router(), cfg, 50, 99));
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  std::filesystem::remove(file);
  EXPECT_EQ(bytes.str().size(), 335112u);
  EXPECT_EQ(fnv1a64(bytes.str()), 8019312969092183381ULL);  // core's FNV-1a of those bytes
}

/// "x1y1_x2y2" -> "x2y2_x1y1": the opposite street of the grid.
std::string opposite(const std::string& e) { return e.substr(3, 2) + "_" + e.substr(0, 2); }

TEST(SyntheticDemand, ConflictingTasksDriveOneCorridorInAlternatingDirections) {
  const Grid g;
  SyntheticDemandConfig cfg;
  cfg.corridors = 1;
  cfg.corridor_min_length_m = 400;
  const auto tasks = generateSyntheticTasks(g.net, g.router(), cfg, 6, 99);
  const auto& a = tasks[0].demand.vehicles.front();
  const auto& first = *std::find_if(g.net.edges.begin(), g.net.edges.end(), [&](const NetEdge& e) { return e.id == a.from; });
  const auto& last = *std::find_if(g.net.edges.begin(), g.net.edges.end(), [&](const NetEdge& e) { return e.id == a.to; });
  EXPECT_GE((last.end - first.start).norm(), 400.0) << "the corridor crosses the area";
  for (const auto& t : tasks) {
    EXPECT_GE(t.demand.vehicles.size(), 15u);
    for (const auto& v : t.demand.vehicles) {
      if (t.index % 2 == 0) {  // A -> B
        EXPECT_EQ(v.from, a.from) << v.id;
        EXPECT_EQ(v.to, a.to) << v.id;
        EXPECT_EQ(v.edges, a.edges) << v.id;
      } else {  // B -> A on the opposite streets
        EXPECT_EQ(v.from, opposite(a.to)) << v.id;
        EXPECT_EQ(v.to, opposite(a.from)) << v.id;
      }
      EXPECT_EQ(v.edges.front(), v.from);
      EXPECT_EQ(v.edges.back(), v.to);
    }
  }
  // The corridors depend on corridor_seed only: another stream seed, the same corridor;
  // speeds, departures, G and the UABS start still come from the task's seed.
  const auto other = generateSyntheticTasks(g.net, g.router(), cfg, 2, 7);
  EXPECT_EQ(other[0].demand.vehicles.front().edges, a.edges);
  EXPECT_NE(config::toJson(other[0]).dump(), config::toJson(tasks[0]).dump());
  bool moved = false;
  for (std::uint64_t s = 2; s < 12 && !moved; ++s) {
    cfg.corridor_seed = s;
    moved = generateSyntheticTasks(g.net, g.router(), cfg, 1, 99)[0].demand.vehicles.front().edges != a.edges;
  }
  EXPECT_TRUE(moved) << "corridor_seed draws the corridor";
}

TEST(SyntheticDemand, GroundUserKTakesCorridorKModC) {
  const Grid g;
  SyntheticDemandConfig cfg;
  cfg.corridors = 2;
  cfg.corridor_min_length_m = 300;
  cfg.area = Area{0, 0, 500, 300};
  const auto corridors = pickCorridors(g.net, g.router(), cfg, *cfg.area);
  ASSERT_EQ(corridors.size(), 2u);
  for (const auto& c : corridors) {
    EXPECT_EQ(c.forward.edges.front(), opposite(c.backward.edges.back()));
    EXPECT_EQ(c.forward.edges.back(), opposite(c.backward.edges.front()));
  }
  const auto tasks = generateSyntheticTasks(g.net, g.router(), cfg, 2, 5);
  for (const auto& t : tasks)
    for (std::size_t k = 0; k < t.demand.vehicles.size(); ++k)
      EXPECT_EQ(t.demand.vehicles[k].edges, corridors[k % 2].route(t.index).edges) << t.index << " " << k;
  // No corridor that long: an error naming the net and the way out.
  cfg.corridor_min_length_m = 5000;
  cfg.max_tries = 50;
  try {
    pickCorridors(g.net, g.router(), cfg, *cfg.area);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("grid.net.xml: conflicting corridors"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("corridor_min_length_m"), std::string::npos) << e.what();
  }
}

TEST(SyntheticDemand, ConfigValidation) {
  SyntheticDemandConfig c;
  EXPECT_THROW(config::readConfig(config::parseJson(R"({"g_min": 20, "g_max": 10})", "c"), c, "c"), ConfigError);
  EXPECT_THROW(config::readConfig(config::parseJson(R"({"p_msg_max": 2})", "c"), c, "c"), ConfigError);
  config::readConfig(config::parseJson(R"({"g_min": 5, "g_max": 5, "area": {"x_min": 0, "y_min": 0, "x_max": 10, "y_max": 10}})", "c"), c, "c");
  EXPECT_EQ(c.g_min, 5);
  EXPECT_TRUE(c.area.has_value());
}

TEST(Penetration, SelectsTheRateAndIsStableAndNested) {
  const int n = 20000;
  for (const double rate : {0.1, 0.3, 0.75}) {
    int chosen = 0;
    for (int k = 0; k < n; ++k) chosen += isGroundUser(17, std::to_string(k) + "veh", rate);
    const double sigma = std::sqrt(rate * (1 - rate) / n);
    EXPECT_NEAR(static_cast<double>(chosen) / n, rate, 4 * sigma) << "rate " << rate;
  }
  for (int k = 0; k < 1000; ++k) {
    const std::string name = std::to_string(k) + "v";  // (not "v" + ...: GCC 12 warns falsely)
    EXPECT_EQ(isGroundUser(3, name, 0.4), isGroundUser(3, name, 0.4));
    if (isGroundUser(3, name, 0.2)) {
      EXPECT_TRUE(isGroundUser(3, name, 0.5)) << "nested";
    }
  }
  EXPECT_TRUE(isGroundUser(1, "x", 1.0));
  EXPECT_FALSE(isGroundUser(1, "x", 0.0));
  int differ = 0;
  for (int k = 0; k < 1000; ++k) differ += isGroundUser(1, std::to_string(k), 0.5) != isGroundUser(2, std::to_string(k), 0.5);
  EXPECT_GT(differ, 400) << "another seed selects other vehicles";
}

}  // namespace
}  // namespace uabs::traffic
