// A flown window's facts and its files in <state>/windows/.
#include "window_task.hpp"

#include <algorithm>
#include <cstdio>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"

namespace uabs::live {

namespace fs = std::filesystem;
using config::Json;

namespace {

std::string stem(int w) {
  char b[32];
  std::snprintf(b, sizeof b, "window-%06d", w);
  return b;
}

}  // namespace

Json WindowTask::facts() const {
  Json j{{"window", window},
              {"start", {start.x(), start.y()}},
              {"seeds", {{"env", seeds.env}, {"traffic", seeds.traffic}, {"actor", seeds.actor}}},
              {"policy_version", policy_version},
              {"live_packets", live_packets},
              {"sim_begin_s", sim_begin_s},
              {"sim_end_s", sim_end_s},
              {"elapsed_end_s", elapsed_end_s},
              {"cut", cut},
              {"sumo_seed", sumo_seed}};
  if (!others.empty()) {
    Json a = Json::array();
    for (const auto& p : others) a.push_back({p.x(), p.y()});
    j["fleet_starts"] = std::move(a);
  }
  return j;
}

WindowTask WindowTask::fromFacts(const Json& j, const std::string& file) {
  try {
    WindowTask w;
    w.window = j.at("window").get<int>();
    w.start = Vec2(j.at("start").at(0).get<double>(), j.at("start").at(1).get<double>());
    w.seeds = {j.at("seeds").at("env").get<std::uint64_t>(), j.at("seeds").at("traffic").get<std::uint64_t>(),
               j.at("seeds").at("actor").get<std::uint64_t>()};
    w.policy_version = j.at("policy_version").get<int>();
    w.live_packets = j.at("live_packets").get<double>();
    w.sim_begin_s = j.at("sim_begin_s").get<double>();
    w.sim_end_s = j.at("sim_end_s").get<double>();
    w.elapsed_end_s = j.at("elapsed_end_s").get<double>();
    w.cut = j.at("cut").get<std::string>();
    w.sumo_seed = j.at("sumo_seed").get<std::uint64_t>();
    for (const auto& p : j.value("fleet_starts", Json::array())) w.others.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
    return w;
  } catch (const Json::exception& e) {
    throw ConfigError(file, "", std::string("not a window file of uabs live: ") + e.what());
  }
}

tasks::TaskInstance WindowTask::identity(int i, int window) {
  tasks::TaskInstance task;
  task.index = i;
  task.id = "window-" + std::to_string(window);
  task.kind = "live";
  return task;
}

tasks::TaskInstance WindowTask::taskInstance(int i, const env::TaskParams& params,
                                             std::optional<double> penetration_rate) const {
  tasks::TaskInstance task = identity(i, window);
  task.penetration_rate = penetration_rate;
  task.params = params;
  task.params.horizon_steps = trace->steps();
  std::vector<Vec2> all{start};  // where the window's UABS 0..U-1 began
  all.insert(all.end(), others.begin(), others.end());
  task.params.setFleetStarts(all);
  task.traffic = std::make_shared<traffic::TraceReplayFactory>(trace);
  task.fixed_traffic = true;
  task.traffic_seed = sumo_seed;
  task.details = Json{{"window", window}, {"sim_begin_s", sim_begin_s}, {"sim_end_s", sim_end_s}, {"cut", cut}};
  return task;
}

void saveWindow(const fs::path& folder, const WindowTask& w) {
  makeDirectories(folder);
  traffic::writeTrace(folder / (stem(w.window) + ".uabstrace"), *w.trace);
  writeFileAtomic(folder / (stem(w.window) + ".json"), w.facts().dump() + "\n");
}

void removeWindow(const fs::path& folder, int window) {
  std::error_code ec;
  fs::remove(folder / (stem(window) + ".json"), ec);  // first: without it the trace is a leftover
  fs::remove(folder / (stem(window) + ".uabstrace"), ec);
}

std::vector<WindowTask> pendingWindows(const fs::path& folder, int after) {
  std::vector<WindowTask> out;
  if (!fs::exists(folder)) return out;
  for (const auto& e : fs::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || e.is_symlink() || e.path().extension() != ".json" || name.rfind("window-", 0) != 0) continue;
    WindowTask w = WindowTask::fromFacts(config::loadJsonFile(e.path().string()), e.path().string());
    if (w.window <= after) continue;
    const fs::path trace = folder / (stem(w.window) + ".uabstrace");
    w.trace = std::make_shared<const traffic::Trace>(traffic::readTrace(trace));
    out.push_back(std::move(w));
  }
  std::sort(out.begin(), out.end(), [](const WindowTask& a, const WindowTask& b) { return a.window < b.window; });
  return out;
}

}  // namespace uabs::live
