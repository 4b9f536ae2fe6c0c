// The live loop's log lines (live_lines.hpp). Key order and values are the log format.
#include "live_lines.hpp"

#include <algorithm>
#include <ostream>

#include "live_learner.hpp"
#include "uabs/core/build_info.hpp"
#include "uabs/runner/run_logs.hpp"

namespace uabs::live {

using config::Json;

namespace {

/// The keys a restart's --set changed, with this run's values ({"config.live.windows": 4}).
Json changedJson(const LiveSettings& s) {
  Json out = Json::object();
  if (s.changed.empty()) return out;
  const Json now{{"config", runner::resolvedJson(s.config)}};
  for (const auto& key : s.changed) {
    std::string pointer = "/" + key;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    const Json::json_pointer p(pointer);
    out[key] = now.contains(p) ? now.at(p) : Json(nullptr);
  }
  return out;
}

}  // namespace

Json startLine(const LiveSettings& s, int learned, int last_learned, const ResumePoint& resume, std::size_t pending) {
  return Json{{"event", "start"},
              {"time", nowIso8601()},
              {"mode", s.connect ? "connect" : "launch"},
              {"sumocfg", s.sumocfg},
              {"connect", s.connect ? Json(s.host + ":" + std::to_string(s.port)) : Json(nullptr)},
              {"seed", s.seed},
              {"build", buildInfo()},
              {"scenario", s.scenario},
              {"changed", changedJson(s)},
              {"resumed", {{"learned", learned}, {"last_learned_window", last_learned}, {"next_window", resume.next_window},
                           {"elapsed_s", resume.elapsed_s}, {"pending_windows", pending}}}};
}

Json simulationJson(const traffic::LiveFacts& facts, const std::string& describe, double begin_s) {
  return Json{{"seed", facts.seed}, {"warmup_s", facts.warmup_s}, {"arguments", facts.arguments},
              {"describe", describe}, {"begin_s", begin_s},
              {"port", facts.port > 0 ? Json(facts.port) : Json(nullptr)},
              {"server_pid", facts.server_pid > 0 ? Json(facts.server_pid) : Json(nullptr)}};
}

Json areaJson(const Area& area) {
  return Json{{"x_min", area.x_min}, {"y_min", area.y_min}, {"x_max", area.x_max}, {"y_max", area.y_max}};
}

namespace {

/// A fleet window's per-UABS columns and totals (docs/logs.md, "Fleet columns").
void addFleetColumns(Json& line, const Flight& f) {
  Json uabs = Json::array();
  double served = 0.0;
  std::int64_t held = 0;
  for (const auto& u : f.uabs) {
    uabs.push_back(Json{{"packets", u.packets},
                        {"coverage", runner::round3(u.coverage)},
                        {"served", runner::round3(u.served)},
                        {"start", runner::pointJson(u.start)},
                        {"end_position", runner::pointJson(u.end)},
                        {"separation_hovers", u.separation_hovers}});
    served += u.served;
    held += u.separation_hovers;
  }
  line["fleet_size"] = f.uabs.size();
  line["served"] = runner::round3(served);
  line["separation_hovers"] = held;
  line["uabs"] = std::move(uabs);
}

}  // namespace

Json windowLine(const Flight& f, const runner::LiveConfig& live, double warmup_s) {
  Json line = windowLineOfOne(f, live, warmup_s);
  if (!f.uabs.empty()) addFleetColumns(line, f);
  // Where every UABS ended, unrounded: what a restart resumes from (the rounded columns
  // would move a restarted UABS by up to half a millimetre).
  Json exact = Json::array();
  if (f.uabs.empty()) exact.push_back({f.end_position.x(), f.end_position.y()});
  for (const auto& u : f.uabs) exact.push_back({u.end.x(), u.end.y()});
  line["resume_positions"] = std::move(exact);
  return line;
}

Json windowLineOfOne(const Flight& f, const runner::LiveConfig& live, double warmup_s) {
  const WindowTask& t = f.task;
  return Json{{"window", t.window},
              {"steps", f.steps},
              {"cut", t.cut},
              {"sim_begin_s", t.sim_begin_s},
              {"sim_end_s", t.sim_end_s},
              {"elapsed_end_s", t.elapsed_end_s},
              {"method", live.deployed},
              {"policy", {{"version", t.policy_version}, {"handover", config::enumName(live.handover)}, {"argmax", live.argmax}}},
              {"packets", f.packets},
              {"coverage", runner::round3(f.coverage)},
              {"ground_users", f.stats.usersJson()},
              {"start", runner::pointJson(t.start)},
              {"end_position", runner::pointJson(f.end_position)},
              {"sumo", {{"seed", t.sumo_seed}, {"warmup_s", warmup_s}}},
              {"seeds", {{"env", t.seeds.env}, {"actor", t.seeds.actor}}},
              {"step_latency_ms", f.stats.latencyJson()},
              {"wall_s", runner::round3(f.wall_s)},
              {"task", f.learnable ? Json("queued") : Json("too_short")}};
}

Json lagJson(const LiveLearner& learner, const Flight& f) {
  return Json{{"learned", learner.learned()},
              {"learning_window", learner.busyWith()},
              {"queued", learner.queued() + (f.learnable ? 1 : 0)},
              {"last_learned_window", learner.lastWindow()},
              {"windows_behind", f.task.window - learner.lastWindow()},
              {"skipped_total", learner.skipped()},
              {"late_steps", f.stats.lateSteps()},
              {"max_late_s", runner::round3(f.stats.maxLate())}};
}

void progressLine(std::ostream& out, const Flight& f, const std::string& deployed, const LiveLearner& learner) {
  out << "live: window " << f.task.window << " (" << f.steps << " steps, " << f.task.cut << ", sim " << f.task.sim_end_s
      << " s): " << deployed << " " << f.packets << " packets, G " << f.stats.usersJson()["mean"]
      << "; learner: " << learner.learned() << " learned, " << learner.queued() << " queued, " << learner.skipped()
      << " skipped" << std::endl;
}

Json endLine(const Ending& ending, const LiveResult& result, const RunTotals& totals) {
  return Json{{"event", "end"},
              {"time", nowIso8601()},
              {"cause", ending.cause},
              {"message", ending.message},
              {"windows_flown", result.windows_flown},
              {"windows_learned", result.windows_learned},
              {"windows_skipped", result.windows_skipped},
              {"learned_total", result.learned_total},
              {"simulated_s", totals.simulated_s},
              {"loop_s", runner::round3(totals.loop_s)},
              {"wall_s", runner::round3(totals.wall_s)},
              {"step_latency_ms", totals.steps->latencyJson()},
              {"ground_users", totals.steps->usersJson()},
              {"learner_failure", totals.learner_failure ? Json(*totals.learner_failure) : Json(nullptr)}};
}

Json startFailedLine(const std::string& message, const std::string& cause) {
  return Json{{"event", "end"}, {"time", nowIso8601()}, {"cause", cause}, {"message", message}};
}

}  // namespace uabs::live
