#include "uabs/service/inspect.hpp"

#include "inspect_fleet.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/service/checkpoint.hpp"
#include "uabs/service/journal.hpp"

namespace uabs::service {

namespace fs = std::filesystem;
using config::Json;

double slope(const std::vector<double>& y) {
  const std::size_t n = y.size();
  if (n < 2) return 0.0;
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < n; ++k) {
    mx += static_cast<double>(k);
    my += y[k];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < n; ++k) {
    sxy += (static_cast<double>(k) - mx) * (y[k] - my);
    sxx += (static_cast<double>(k) - mx) * (static_cast<double>(k) - mx);
  }
  return sxx > 0 ? sxy / sxx : 0.0;
}

namespace {

/// "12.3" (attempt "<seq>.<n>") -> seq 12, n 3.
std::pair<int, int> attemptParts(const std::string& a) {
  const auto dot = a.find('.');
  if (dot == std::string::npos) return {-1, 0};
  try {
    return {std::stoi(a.substr(0, dot)), std::stoi(a.substr(dot + 1))};
  } catch (...) {
    return {-1, 0};
  }
}

double mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
  if (to <= from) return 0.0;
  double s = 0;
  for (std::size_t k = from; k < to; ++k) s += v[k];
  return s / static_cast<double>(to - from);
}

Json trendOf(const std::vector<double>& y) {
  const std::size_t n = y.size();
  const std::size_t third = std::max<std::size_t>(1, n / 3);
  Json j{{"slope_per_task", std::round(slope(y) * 1000.0) / 1000.0}};
  if (n > 0) {
    j["first_third_mean"] = std::round(mean(y, 0, std::min(third, n)) * 1000.0) / 1000.0;
    j["last_third_mean"] = std::round(mean(y, n - std::min(third, n), n) * 1000.0) / 1000.0;
  }
  return j;
}

std::string csvField(const Json& v) {
  if (v.is_null()) return "";
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n") != std::string::npos) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }
  return s;
}

}  // namespace

void describeCheckpoint(const fs::path& state, Json& summary) {
  try {
    if (const auto c = currentCheckpoint(state))
      summary["checkpoint"] = {{"version", c->version}, {"tasks_done", c->tasks_done}, {"time", c->time},
                               {"store_files", c->store_files}, {"folder", c->folder.string()}};
  } catch (const std::exception& e) {
    summary["checkpoint"] = {{"error", e.what()}};
  }
}

void formatCheckpoint(const Json& s, std::ostream& o) {
  if (!s.contains("checkpoint")) return;
  const auto& c = s["checkpoint"];
  if (c.contains("error"))
    o << "checkpoint: UNREADABLE: " << c["error"].get<std::string>() << "\n";
  else
    o << "checkpoint: version " << c.value("version", 0) << ", " << c.value("tasks_done", 0) << " tasks, "
      << c.value("store_files", 0) << " stored experience sets, written " << c.value("time", "") << "\n";
}

namespace {

/// The files `uabs inspect` reads for `path` (a state folder, a folder with the logs, or
/// one of the two logs) and the service state folder, if any.
struct InspectSources {
  fs::path tasks_file, episodes_file, state;
};

InspectSources locate(const fs::path& path) {
  InspectSources f;
  if (fs::is_directory(path)) {
    if (fs::exists(path / "journal.jsonl")) f.state = path;
    const fs::path logs = fs::exists(path / "logs") ? path / "logs" : path;
    f.tasks_file = logs / "tasks.jsonl";
    f.episodes_file = logs / "episodes.jsonl";
  } else if (fs::exists(path)) {
    const fs::path folder = path.parent_path();
    if (path.filename() == "episodes.jsonl") {
      f.episodes_file = path;
      f.tasks_file = folder / "tasks.jsonl";
    } else {
      f.tasks_file = path;
      f.episodes_file = folder / "episodes.jsonl";
    }
    if (fs::exists(folder.parent_path() / "journal.jsonl")) f.state = folder.parent_path();
    if (fs::exists(folder / "journal.jsonl")) f.state = folder;
  } else {
    throw IoError(path.string() + ": no such file or folder");
  }
  if (f.state.empty() && !fs::exists(f.tasks_file) && !fs::exists(f.episodes_file))
    throw IoError(path.string() + ": neither a service state folder nor a folder with tasks.jsonl / episodes.jsonl");
  return f;
}

/// The service's settings and checkpoint into `summary`.
void describeState(const fs::path& state, Json& summary) {
  summary["state"] = state.string();
  if (fs::exists(state / "service.json")) {
    const Json s = config::loadJsonFile((state / "service.json").string());
    summary["service"] = {{"method", s.value("method", "")},
                          {"seed", s.value("seed", 0)},
                          {"episodes", s["config"]["experiment"].value("episodes", 0)},
                          {"generate", s.value("generate", 0)}};
  }
  describeCheckpoint(state, summary);
}

/// The attempts whose lines count: the journal's completed ones; without a journal, the
/// last attempt of each task that has a task line.
std::set<std::string> countedAttempts(const std::map<int, TaskRecord>& journal, const std::vector<Json>& task_lines,
                                      bool have_state) {
  std::set<std::string> completed;
  for (const auto& [seq, r] : journal)
    if (r.status == TaskStatus::Done) completed.insert(r.completed_attempt);
  if (have_state) return completed;
  std::map<int, std::pair<int, std::string>> last;  // seq -> (n, attempt)
  for (const auto& t : task_lines) {
    const std::string a = t.value("attempt", "");
    if (a.empty()) continue;
    const auto [seq, n] = attemptParts(a);
    auto& l = last[seq];
    if (n >= l.first) l = {n, a};
  }
  for (const auto& [seq, l] : last) completed.insert(l.second);
  return completed;
}

/// The journal's counts by status, the aborted attempts and the failed tasks into `summary`.
void describeJournal(const std::map<int, TaskRecord>& journal, const InspectData& d, Json& summary) {
  Json counts{{"done", 0}, {"failed", 0}, {"queued", 0}, {"running", 0}};
  int aborted_attempts = 0;
  Json failed = Json::array();
  for (const auto& [seq, r] : journal) {
    counts[statusName(r.status)] = counts[statusName(r.status)].get<int>() + 1;
    aborted_attempts += std::max(0, r.attempts - (r.status == TaskStatus::Queued ? 0 : 1));
    if (r.status == TaskStatus::Failed)
      failed.push_back({{"seq", seq}, {"name", r.name}, {"error", r.failure.value("error", "")},
                        {"field", r.failure.value("field", "")}, {"message", r.failure.value("message", "")}});
  }
  if (journal.empty()) counts["done"] = d.tasks.size();
  summary["tasks"] = counts;
  summary["aborted_attempts"] = aborted_attempts;
  summary["failed"] = failed;
  summary["dropped_lines"] = {{"tasks", d.dropped_task_lines}, {"episodes", d.dropped_episode_lines}};
  summary["unparsable_lines"] = d.unparsable_lines;
}

/// Per task: mean, first-episode and best packets, episodes to 90 %; and their trends.
void describeTasks(const std::vector<Json>& tasks, Json& summary) {
  std::vector<double> mean_packets, first, to90;
  Json rows = Json::array();
  for (const auto& t : tasks) {
    const auto& packets = t.value("packets", Json::array());
    double best = 0;
    for (const auto& p : packets) best = std::max(best, p.get<double>());
    mean_packets.push_back(t.value("mean_packets", 0.0));
    first.push_back(packets.empty() ? 0.0 : packets.front().get<double>());
    if (t.contains("episodes_to_90pct")) to90.push_back(t["episodes_to_90pct"].get<double>());
    rows.push_back({{"task", t.value("task", 0)}, {"seq", t.value("seq", -1)}, {"id", t.value("task_id", "")},
                    {"G", t.value("G", Json())}, {"mean_packets", t.value("mean_packets", 0.0)},
                    {"first_episode_packets", first.back()}, {"best_packets", best},
                    {"episodes_to_90pct", t.value("episodes_to_90pct", Json())},
                    {"wall_seconds", t.value("wall_seconds", t.value("seconds", 0.0))}});
  }
  summary["per_task"] = rows;
  summary["trend"] = {{"mean_packets", trendOf(mean_packets)},
                      {"first_episode_packets", trendOf(first)},
                      {"episodes_to_90pct", trendOf(to90)}};
}

}  // namespace

InspectData inspect(const fs::path& path) {
  if (fs::is_directory(path) && fs::exists(path / "live.json")) return inspectLive(path);
  InspectData d;
  const InspectSources f = locate(path);
  Json summary;
  summary["path"] = path.string();
  std::map<int, TaskRecord> journal;
  if (!f.state.empty()) {
    journal = replayJournal(f.state / "journal.jsonl");
    describeState(f.state, summary);
  }
  std::vector<Json> task_lines =
      fs::exists(f.tasks_file) ? readJsonLines(f.tasks_file, d.unparsable_lines) : std::vector<Json>{};
  std::vector<Json> episode_lines =
      fs::exists(f.episodes_file) ? readJsonLines(f.episodes_file, d.unparsable_lines) : std::vector<Json>{};
  const std::set<std::string> completed = countedAttempts(journal, task_lines, !f.state.empty());
  auto keep = [&](const Json& line) {
    const std::string a = line.value("attempt", "");
    return a.empty() || completed.count(a) != 0;
  };
  for (auto& t : task_lines) {
    if (keep(t))
      d.tasks.push_back(std::move(t));
    else
      ++d.dropped_task_lines;
  }
  for (auto& e : episode_lines) {
    if (keep(e))
      d.episodes.push_back(std::move(e));
    else
      ++d.dropped_episode_lines;
  }
  std::stable_sort(d.tasks.begin(), d.tasks.end(),
                   [](const Json& a, const Json& b) { return a.value("task", 0) < b.value("task", 0); });
  describeJournal(journal, d, summary);
  describeTasks(d.tasks, summary);
  if (Json fleet = fleetOfTasks(d.tasks, f.state); !fleet.is_null()) summary["fleet"] = std::move(fleet);
  d.summary = std::move(summary);
  return d;
}

std::string formatSummary(const InspectData& d) {
  const Json& s = d.summary;
  if (s.contains("live")) return formatLiveSummary(d);
  std::ostringstream o;
  char buf[400];
  o << "uabs inspect " << s.value("path", "") << "\n";
  if (s.contains("service")) {
    const auto& v = s["service"];
    o << "service: method " << v.value("method", "") << ", seed " << v.value("seed", 0) << ", N = "
      << v.value("episodes", 0) << " episodes per task\n";
  }
  formatCheckpoint(s, o);
  const auto& t = s["tasks"];
  o << "tasks: " << t.value("done", 0) << " done, " << t.value("failed", 0) << " failed, " << t.value("queued", 0)
    << " queued, " << t.value("running", 0) << " running; " << s.value("aborted_attempts", 0)
    << " aborted attempts (their lines dropped: " << s["dropped_lines"].value("tasks", 0) << " task, "
    << s["dropped_lines"].value("episodes", 0) << " episode)\n";
  if (s.value("unparsable_lines", 0) > 0) o << "warning: " << s["unparsable_lines"].get<int>() << " unparsable lines\n";
  if (!s["failed"].empty()) {
    o << "failed:\n";
    for (const auto& f : s["failed"]) {
      std::snprintf(buf, sizeof buf, "  %6d  %-28s %-10s %s\n", f.value("seq", 0), f.value("name", "").c_str(),
                    f.value("error", "").c_str(), f.value("message", "").c_str());
      o << buf;
    }
  }
  const auto& rows = s["per_task"];
  if (!rows.empty()) {
    o << "per task:\n";
    std::snprintf(buf, sizeof buf, "  %5s %6s %-28s %4s %8s %8s %8s %6s %8s\n", "i", "seq", "id", "G", "mean", "first",
                  "best", "to90%", "wall s");
    o << buf;
    for (const auto& r : rows) {
      std::string id = r.value("id", "");
      if (id.size() > 28) id = id.substr(0, 25) + "...";
      const std::string g = r["G"].is_null() ? "-" : r["G"].dump();
      const std::string to90 = r["episodes_to_90pct"].is_null() ? "-" : r["episodes_to_90pct"].dump();
      std::snprintf(buf, sizeof buf, "  %5d %6d %-28s %4s %8.1f %8.1f %8.1f %6s %8.2f\n", r.value("task", 0),
                    r.value("seq", -1), id.c_str(), g.c_str(), r.value("mean_packets", 0.0),
                    r.value("first_episode_packets", 0.0), r.value("best_packets", 0.0), to90.c_str(),
                    r.value("wall_seconds", 0.0));
      o << buf;
    }
    const auto& tr = s["trend"];
    auto line = [&](const char* label, const Json& j, const char* better) {
      if (!j.contains("first_third_mean")) return;
      std::snprintf(buf, sizeof buf, "  %-24s first third %8.2f -> last third %8.2f  (slope %+.3f per task; %s is better)\n",
                    label, j.value("first_third_mean", 0.0), j.value("last_third_mean", 0.0),
                    j.value("slope_per_task", 0.0), better);
      o << buf;
    };
    o << "trend of the adaptation speed:\n";
    line("mean packets / episode", tr["mean_packets"], "higher");
    line("first-episode packets", tr["first_episode_packets"], "higher");
    line("episodes to 90% of best", tr["episodes_to_90pct"], "lower");
  }
  formatFleet(s, o);
  return o.str();
}

void writeTasksCsv(const InspectData& d, const fs::path& file) {
  std::ostringstream o;
  o << "task,seq,attempt,task_id,source,file,G,uabs_x,uabs_y,episodes,mean_packets,first_episode_packets,best_episode,"
       "episodes_to_90pct,wall_seconds,packets\n";
  for (const auto& t : d.tasks) {
    const Json start = t.value("uabs_start", Json::array({nullptr, nullptr}));
    std::string packets;
    for (const auto& p : t.value("packets", Json::array())) {
      if (!packets.empty()) packets.push_back(' ');
      packets.append(p.dump());
    }
    o << csvField(t.value("task", Json())) << ',' << csvField(t.value("seq", Json())) << ','
      << csvField(t.value("attempt", Json())) << ',' << csvField(t.value("task_id", Json())) << ','
      << csvField(t.value("source", Json())) << ',' << csvField(t.value("file", Json())) << ','
      << csvField(t.value("G", Json())) << ',' << csvField(start.size() > 0 ? start[0] : Json()) << ','
      << csvField(start.size() > 1 ? start[1] : Json()) << ',' << csvField(t.value("episodes", Json())) << ','
      << csvField(t.value("mean_packets", Json())) << ',' << csvField(t.value("first_episode_packets", Json())) << ','
      << csvField(t.value("best_episode", Json())) << ',' << csvField(t.value("episodes_to_90pct", Json())) << ','
      << csvField(t.value("wall_seconds", t.value("seconds", Json()))) << ',' << csvField(Json(packets)) << '\n';
  }
  writeFileAtomic(file, o.str());
}

void writeEpisodesCsv(const InspectData& d, const fs::path& file) {
  std::ostringstream o;
  o << "task,attempt,task_id,episode,packets,return,coverage,packets_made,packets_deliverable\n";
  for (const auto& e : d.episodes)
    o << csvField(e.value("task", Json())) << ',' << csvField(e.value("attempt", Json())) << ','
      << csvField(e.value("task_id", Json())) << ',' << csvField(e.value("episode", Json())) << ','
      << csvField(e.value("packets", Json())) << ',' << csvField(e.value("return", Json())) << ','
      << csvField(e.value("coverage", Json())) << ',' << csvField(e.value("packets_made", Json())) << ','
      << csvField(e.value("packets_deliverable", Json())) << '\n';
  writeFileAtomic(file, o.str());
}

}  // namespace uabs::service
