#pragma once
/// \file synthetic_demand.hpp
/// Synthetic ground-user demand on any road net: the paper's urban task distribution
/// (Section IV-B): G ground users drawn in [15, 30], random routes between random edges,
/// speeds drawn around v_g = 10 m/s, random start times t_g, p_msg, and a random UABS
/// start inside the operating area; K tasks from one seed.
///
/// SUMO-free: the generator needs only a description of the net (NetInfo) and a router
/// (a function from two edges to a route). The SUMO integration supplies both
/// (sumo_traffic.hpp: generateSyntheticTasks(SumoConfig, ...)); tests can supply their own.
/// A demand is plain data with the config-fields pattern, so a task file carries it as
/// JSON and a malformed one is reported with the file and the field
/// (`tasks.json: tasks[3].demand.vehicles[7].max_speed_mps: must be > 0 (got -1)`).

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/core/geometry.hpp"

namespace uabs::traffic {

/// One road of the net (a SUMO edge without internal junction edges).
struct NetEdge {
  std::string id;
  double length_m = 0.0;
  Vec2 start = Vec2::Zero();  ///< first point of the edge's first lane shape
  Vec2 end = Vec2::Zero();    ///< last point
  bool passenger = true;      ///< some lane allows vClass passenger

  /// Both ends inside `area`.
  bool inside(const Area& area) const { return area.contains(start) && area.contains(end); }
};

/// What the generator needs to know about a net.
struct NetInfo {
  std::string source;  ///< the net or .sumocfg it was read from (for messages)
  Area boundary;       ///< the net's boundary (SUMO convBoundary, net x/y metres)
  std::vector<NetEdge> edges;
};

/// A route between two edges: the edges travelled and the length in metres.
struct RouteFound {
  std::vector<std::string> edges;
  double length_m = 0.0;
};

/// The edges a ground user may start or end on: the net's passenger edges with both ends
/// inside the operating area (the synthetic tasks and the conflicting corridors draw from
/// them), and whether a route keeps inside the area.
class AreaEdges {
 public:
  AreaEdges(const NetInfo& net, const Area& area);
  const std::vector<const NetEdge*>& candidates() const noexcept { return candidates_; }
  /// Every edge of `r` is an edge of the net inside the area.
  bool routeInside(const RouteFound& r) const;

 private:
  Area area_;
  std::vector<const NetEdge*> candidates_;
  std::unordered_map<std::string, const NetEdge*> by_id_;
};
/// Finds a route from one edge to another; an empty `edges` means no route.
using Router = std::function<RouteFound(const std::string& from, const std::string& to)>;

/// One ground user of a synthetic task.
struct DemandVehicle {
  std::string id;                  ///< SUMO vehicle id (unique in the task and the scenario)
  std::string from;                ///< first edge
  std::string to;                  ///< last edge
  std::vector<std::string> edges;  ///< the route; empty = route from `from` to `to` at reset
  double depart_s = 0.0;           ///< departure, seconds after t = 0 (t_g times the step)
  double max_speed_mps = 10.0;     ///< v_g (SUMO's maxSpeed of this vehicle)
  std::string vtype;               ///< SUMO vType; empty = DEFAULT_VEHTYPE

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("id", id, any(), "SUMO vehicle id");
    v("from", from, any(), "first edge of the route");
    v("to", to, any(), "last edge of the route");
    v("edges", edges, any(), "the route's edges; empty = routed from `from` to `to` at reset");
    v("depart_s", depart_s, nonNegative(), "departure [s after t = 0]");
    v("max_speed_mps", max_speed_mps, positive(), "v_g: the vehicle's maximum speed [m/s]");
    v("vtype", vtype, any(), "SUMO vType id; empty = DEFAULT_VEHTYPE");
  }
  template <class R>
  void validate(const R& r) const {
    if (id.empty()) r.failField("id", "must not be empty");
    if (edges.empty() && (from.empty() || to.empty())) r.failField("edges", "give `edges`, or both `from` and `to`");
    if (!edges.empty() && !from.empty() && edges.front() != from)
      r.failField("from", "\"" + from + "\" is not the first of `edges` (\"" + edges.front() + "\")");
    if (!edges.empty() && !to.empty() && edges.back() != to)
      r.failField("to", "\"" + to + "\" is not the last of `edges` (\"" + edges.back() + "\")");
  }
};

/// The ground users a task adds to a SUMO scenario.
struct SyntheticDemand {
  std::vector<DemandVehicle> vehicles;

  template <class V>
  void fields(V& v) {
    v("vehicles", vehicles, config::any(), "ground users added to the scenario");
  }
  template <class R>
  void validate(const R& r) const;  // unique ids
};

/// The synthetic task distribution (defaults: the paper's urban scenario, Table I).
struct SyntheticDemandConfig {
  int g_min = 15;                  ///< G is uniform in [g_min, g_max]
  int g_max = 30;
  double speed_mean_mps = 10.0;    ///< v_g ~ N(mean, std) clamped to [min, max]
  double speed_std_mps = 1.0;
  double speed_min_mps = 3.0;
  double speed_max_mps = 20.0;
  int depart_min_step = 1;         ///< t_g uniform in {min, ..., max}
  int depart_max_step = 60;
  double step_s = 1.0;             ///< seconds per step (depart_s = t_g step_s)
  double p_msg_min = 1.0;          ///< p_msg uniform in [min, max] (Table I: 1)
  double p_msg_max = 1.0;
  std::optional<Area> area;        ///< operating area; null = the net boundary
  double min_route_length_m = 300.0;
  bool routes_inside_area = true;  ///< every edge of a route lies inside the area
  int max_tries = 400;             ///< draws per ground user before giving up
  std::string id_prefix = "gue";   ///< ids: <prefix><task index>_<k>
  std::string vtype;               ///< SUMO vType of the ground users; empty = default
  /// Conflicting tasks (corridors.hpp): 0 = routes between random edges (the paper); C > 0 =
  /// ground user k of task i drives corridor k mod C, from A to B on even i, B to A on odd i.
  int corridors = 0;
  double corridor_min_length_m = 1000.0;  ///< straight-line length of a corridor, at least
  std::uint64_t corridor_seed = 1;        ///< the corridors' draw (the same for stream and held-out tasks)

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("g_min", g_min, between(1, 100000), "fewest ground users per task (G, paper: 15)");
    v("g_max", g_max, between(1, 100000), "most ground users per task (G, paper: 30)");
    v("speed_mean_mps", speed_mean_mps, positive(), "mean of v_g [m/s] (Table I: 10)");
    v("speed_std_mps", speed_std_mps, nonNegative(), "standard deviation of v_g [m/s]");
    v("speed_min_mps", speed_min_mps, positive(), "v_g is clamped to at least this [m/s]");
    v("speed_max_mps", speed_max_mps, positive(), "v_g is clamped to at most this [m/s]");
    v("depart_min_step", depart_min_step, between(0, 10000000), "earliest start step t_g");
    v("depart_max_step", depart_max_step, between(0, 10000000), "latest start step t_g");
    v("step_s", step_s, positive(), "seconds per step (depart_s = t_g * step_s)");
    v("p_msg_min", p_msg_min, probability(), "p_msg is uniform in [p_msg_min, p_msg_max]");
    v("p_msg_max", p_msg_max, probability(), "p_msg is uniform in [p_msg_min, p_msg_max]");
    v("area", area, any(), "operating area [m]; null = the net boundary (paper: 1500 m x 900 m of Bologna)");
    v("min_route_length_m", min_route_length_m, nonNegative(), "shortest accepted route [m]");
    v("routes_inside_area", routes_inside_area, any(), "accept only routes whose edges all lie inside the area");
    v("max_tries", max_tries, between(1, 100000000), "route draws per ground user before the generator gives up");
    v("id_prefix", id_prefix, any(), "vehicle ids are <id_prefix><task>_<k>");
    v("vtype", vtype, any(), "SUMO vType of the ground users; empty = DEFAULT_VEHTYPE");
    v("corridors", corridors, between(0, 1000),
      "0 = routes between random edges (the paper); C > 0 = conflicting tasks: ground users drive C corridors "
      "fixed per net, from A to B on even tasks and from B to A on odd tasks (docs/model.md)");
    v("corridor_min_length_m", corridor_min_length_m, nonNegative(),
      "corridors > 0: shortest straight-line distance from a corridor's start to its end [m]");
    v("corridor_seed", corridor_seed, any(), "corridors > 0: seed of the corridors' draw (not of the tasks)");
  }
  template <class R>
  void validate(const R& r) const {
    if (g_max < g_min) r.failField("g_max", "must be >= g_min");
    if (speed_max_mps < speed_min_mps) r.failField("speed_max_mps", "must be >= speed_min_mps");
    if (depart_max_step < depart_min_step) r.failField("depart_max_step", "must be >= depart_min_step");
    if (p_msg_max < p_msg_min) r.failField("p_msg_max", "must be >= p_msg_min");
    if (id_prefix.empty()) r.failField("id_prefix", "must not be empty");
  }
};

/// One task of the synthetic distribution: tau_0 = [p_u[0], tau] with tau's ground users.
struct SyntheticTask {
  int index = 0;                       ///< i, the task's place in the stream
  std::uint64_t seed = 0;              ///< the seed it was drawn with
  Area area;                           ///< operating area
  std::array<double, 2> uabs_start{};  ///< p_u[0] [m]
  double p_msg = 1.0;
  SyntheticDemand demand;              ///< G = demand.vehicles.size()

  Vec2 uabsStart() const { return {uabs_start[0], uabs_start[1]}; }

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("index", index, between(0, 1e9), "task index i");
    v("seed", seed, any(), "seed the task was drawn with");
    v("area", area, any(), "operating area [m]");
    v("uabs_start", uabs_start, any(), "UABS start p_u[0] = [x, y] [m]");
    v("p_msg", p_msg, probability(), "p_msg");
    v("demand", demand, any(), "the ground users");
  }
  template <class R>
  void validate(const R& r) const {
    if (!area.contains(uabsStart())) r.failField("uabs_start", "lies outside the area");
  }
};

struct Corridor;  // corridors.hpp

/// Draws task `index` from `seed` (the generator is deterministic given both, the net and
/// the router). Throws Error naming the net when it cannot find enough routable ground
/// users (e.g. an area with no passenger road). With `corridors` (non-null and non-empty, from
/// pickCorridors) ground user k takes (*corridors)[k mod C].route(index) instead of a drawn route.
SyntheticTask generateSyntheticTask(const NetInfo& net, const Router& route, const SyntheticDemandConfig& config,
                                    std::uint64_t seed, int index, const std::vector<Corridor>* corridors = nullptr);

/// K tasks from one seed: task i is drawn with deriveSeed(seed, i); with config.corridors > 0
/// over the corridors pickCorridors draws once for the stream.
std::vector<SyntheticTask> generateSyntheticTasks(const NetInfo& net, const Router& route,
                                                  const SyntheticDemandConfig& config, int k, std::uint64_t seed);

/// JSON (de)serialisation (config-fields pattern: unknown keys and bad values are errors
/// naming `file` and the key path).
config::Json demandToJson(const SyntheticDemand& demand);
SyntheticDemand demandFromJson(const config::Json& j, const std::string& file, const std::string& path = {});
config::Json tasksToJson(const std::vector<SyntheticTask>& tasks);
std::vector<SyntheticTask> tasksFromJson(const config::Json& j, const std::string& file);
/// Writes / reads a task stream file {"tasks": [...]}.
void writeTasksFile(const std::string& path, const std::vector<SyntheticTask>& tasks);
std::vector<SyntheticTask> readTasksFile(const std::string& path);

template <class R>
void SyntheticDemand::validate(const R& r) const {
  std::map<std::string, std::size_t> seen;
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    const auto [it, fresh] = seen.emplace(vehicles[k].id, k);
    if (!fresh)
      r.failField("vehicles", "vehicle id \"" + vehicles[k].id + "\" appears twice (entries " + std::to_string(it->second) +
                                  " and " + std::to_string(k) + ")");
  }
}

}  // namespace uabs::traffic
