// `uabs inspect`: a fleet's per-UABS summary and a `uabs live` state folder's summary
// (inspect_fleet.hpp).

#include "inspect_fleet.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "uabs/core/files.hpp"
#include "uabs/runner/run_logs.hpp"

namespace uabs::service {

namespace fs = std::filesystem;
using config::Json;
using runner::round3;

namespace {

double meanOf(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

/// The numbers of `j` (one number, or an array of them: one per episode) into `out`.
void addNumbers(const Json& j, std::vector<double>& out) {
  if (j.is_number()) out.push_back(j.get<double>());
  if (j.is_array())
    for (const auto& x : j)
      if (x.is_number()) out.push_back(x.get<double>());
}

/// Per UABS u over `lines` (each with "uabs"[u]): the mean and last of its `packets_key`,
/// the means of its coverage and served (numbers or per-episode arrays), and its last
/// `where_key` (a position). Null when no line has per-UABS columns (one UABS).
Json perUabs(const std::vector<Json>& lines, const char* packets_key, const char* where_key) {
  std::size_t U = 0;
  for (const auto& l : lines)
    if (l.contains("uabs") && l["uabs"].is_array()) U = std::max(U, l["uabs"].size());
  if (U == 0) return Json();
  Json out = Json::array();
  for (std::size_t u = 0; u < U; ++u) {
    std::vector<double> packets, coverage, served;
    Json where;
    for (const auto& l : lines) {
      if (!l.contains("uabs") || !l["uabs"].is_array() || l["uabs"].size() <= u || !l["uabs"][u].is_object()) continue;
      const Json& x = l["uabs"][u];
      packets.push_back(x.value(packets_key, 0.0));
      addNumbers(x.value("coverage", Json()), coverage);
      addNumbers(x.value("served", Json()), served);
      where = x.value(where_key, Json());
    }
    out.push_back({{"uabs", u},
                   {"mean_packets", round3(meanOf(packets))},
                   {"last_packets", packets.empty() ? 0.0 : packets.back()},
                   {"coverage", round3(meanOf(coverage))},
                   {"served", round3(meanOf(served))},
                   {where_key, where}});
  }
  return out;
}

/// The fleet record of a summary: its size and learning mode from the configuration (when
/// it has them) and the per-UABS columns.
Json fleetRecord(Json uabs, const Json& config) {
  Json f{{"size", uabs.size()}};
  const Json fleet = config.is_object() ? config.value("fleet", Json::object()) : Json::object();
  if (fleet.contains("learning")) f["learning"] = fleet["learning"];
  f["uabs"] = std::move(uabs);
  return f;
}

std::string point(const Json& p) {
  if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "[%.1f, %.1f]", p[0].get<double>(), p[1].get<double>());
  return buf;
}

}  // namespace

Json fleetOfTasks(const std::vector<Json>& tasks, const fs::path& state) {
  Json uabs = perUabs(tasks, "mean_packets", "start");
  if (uabs.is_null()) return Json();
  Json config;
  if (!state.empty() && fs::exists(state / "service.json")) {
    try {
      config = config::loadJsonFile((state / "service.json").string()).value("config", Json::object());
    } catch (const std::exception&) {  // the rest of the summary says what is wrong with it
    }
  }
  return fleetRecord(std::move(uabs), config);
}

InspectData inspectLive(const fs::path& state) {
  InspectData d;
  Json summary;
  summary["path"] = state.string();
  const Json settings = config::loadJsonFile((state / "live.json").string());
  const Json config = settings.value("config", Json::object());
  const Json live = config.value("live", Json::object());
  describeCheckpoint(state, summary);
  const fs::path logs = state / "live";
  const auto windows = fs::exists(logs / "windows.jsonl") ? readJsonLines(logs / "windows.jsonl", d.unparsable_lines)
                                                          : std::vector<Json>{};
  const auto tasks = fs::exists(logs / "tasks.jsonl") ? readJsonLines(logs / "tasks.jsonl", d.unparsable_lines)
                                                      : std::vector<Json>{};
  int skipped = 0;
  for (const auto& t : tasks) skipped += t.value("skipped", false) ? 1 : 0;
  std::vector<double> packets, coverage;
  for (const auto& w : windows) {
    packets.push_back(w.value("packets", 0.0));
    coverage.push_back(w.value("coverage", 0.0));
  }
  summary["live"] = {{"deployed", live.value("deployed", "")},
                     {"shadows", live.value("shadows", Json::array())},
                     {"seed", settings.value("seed", 0)},
                     {"episodes", live.value("episodes", 0)},
                     {"window_steps", live.value("window_steps", 0)},
                     {"windows", windows.size()},
                     {"learned", static_cast<int>(tasks.size()) - skipped},
                     {"skipped", skipped},
                     {"mean_packets", round3(meanOf(packets))},
                     {"last_packets", packets.empty() ? 0.0 : packets.back()},
                     {"mean_coverage", round3(meanOf(coverage))},
                     {"last_coverage", coverage.empty() ? 0.0 : coverage.back()},
                     {"end_position", windows.empty() ? Json() : windows.back().value("end_position", Json())}};
  if (Json uabs = perUabs(windows, "packets", "end_position"); !uabs.is_null())
    summary["fleet"] = fleetRecord(std::move(uabs), config);
  summary["unparsable_lines"] = d.unparsable_lines;
  d.summary = std::move(summary);
  return d;
}

void formatFleet(const Json& summary, std::ostream& o) {
  if (!summary.contains("fleet")) return;
  const Json& f = summary["fleet"];
  const bool live = summary.contains("live");
  o << "fleet: " << f.value("size", 0) << " UABS";
  if (f.contains("learning")) o << " (" << f["learning"].get<std::string>() << ")";
  o << "; per UABS, packets per " << (live ? "window" : "task") << " (mean over the " << (live ? "windows" : "tasks")
    << ", the last one's), coverage and served (means):\n";
  char buf[200];
  std::snprintf(buf, sizeof buf, "  %5s %9s %9s %9s %9s  %s\n", "uabs", "mean", "last", "coverage", "served",
                live ? "last end position" : "start in the last task");
  o << buf;
  const char* where = live ? "end_position" : "start";
  for (const auto& u : f["uabs"]) {
    std::snprintf(buf, sizeof buf, "  %5d %9.1f %9.1f %9.3f %9.3f  %s\n", u.value("uabs", 0), u.value("mean_packets", 0.0),
                  u.value("last_packets", 0.0), u.value("coverage", 0.0), u.value("served", 0.0),
                  point(u.value(where, Json())).c_str());
    o << buf;
  }
}

std::string formatLiveSummary(const InspectData& d) {
  const Json& s = d.summary;
  const Json& l = s["live"];
  std::ostringstream o;
  o << "uabs inspect " << s.value("path", "") << "\n";
  std::string shadows;
  for (const auto& m : l.value("shadows", Json::array())) shadows += (shadows.empty() ? "" : ", ") + m.get<std::string>();
  o << "live: deployed " << l.value("deployed", "") << (shadows.empty() ? "" : ", shadows " + shadows) << "; seed "
    << l.value("seed", 0) << ", N = " << l.value("episodes", 0) << " episodes per window of " << l.value("window_steps", 0)
    << " steps\n";
  formatCheckpoint(s, o);
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "windows: %d flown, %d learned, %d skipped; packets per window: mean %.1f, last %.1f; coverage: mean "
                "%.3f, last %.3f; last end position %s\n",
                l.value("windows", 0), l.value("learned", 0), l.value("skipped", 0), l.value("mean_packets", 0.0),
                l.value("last_packets", 0.0), l.value("mean_coverage", 0.0), l.value("last_coverage", 0.0),
                point(l.value("end_position", Json())).c_str());
  o << buf;
  if (s.value("unparsable_lines", 0) > 0) o << "warning: " << s["unparsable_lines"].get<int>() << " unparsable lines\n";
  formatFleet(s, o);
  return o.str();
}

}  // namespace uabs::service
