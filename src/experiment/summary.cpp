#include "uabs/experiment/summary.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/experiment/experiment_pairs.hpp"

namespace uabs::service {

namespace fs = std::filesystem;
using config::Json;

namespace {

double mean(const std::vector<double>& x) {
  return x.empty() ? 0.0 : std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

double stddev(const std::vector<double>& x) {  // sample standard deviation (n - 1)
  if (x.size() < 2) return 0.0;
  const double m = mean(x);
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}

double r3(double x) { return std::round(x * 1000.0) / 1000.0; }

/// tasks.jsonl of a pair: mean packets per task, by task index.
std::vector<double> readTaskMeans(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw IoError(file.string() + ": cannot open");
  std::map<int, double> by_task;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const Json j = config::parseJson(line, file.string());
    by_task[j.at("task").get<int>()] = j.at("mean_packets").get<double>();
  }
  std::vector<double> out;
  for (const auto& [k, v] : by_task) out.push_back(v);
  return out;
}

/// The held-out evaluation (heldout.hpp), only when it is enabled: per method, stream
/// position i and n, the mean over held-out tasks of the packets after n episodes
/// (mean +- std over seeds), and CoMPS against each other learner, paired by seed.
Json heldoutSummary(const fs::path& out, const Json& config) {
  using Cell = std::map<std::uint64_t, double>;  // seed -> mean over held-out tasks
  std::map<std::string, std::map<std::pair<int, int>, Cell>> cells;
  for (const auto& m : config.at("experiment").at("methods")) {
    for (const auto& sd : config.at("experiment").at("seeds")) {
      const std::uint64_t seed = sd.get<std::uint64_t>();
      const fs::path folder = out / m.get<std::string>() / ("seed_" + std::to_string(seed));
      if (!fs::exists(folder / "done.json") || !fs::exists(folder / "heldout.jsonl")) continue;
      std::map<std::pair<int, int>, std::vector<double>> v;
      std::ifstream in(folder / "heldout.jsonl");
      for (std::string line; std::getline(in, line);) {
        if (line.empty()) continue;
        const Json j = Json::parse(line);
        v[{j.at("after_task").get<int>(), j.at("episodes_n").get<int>()}].push_back(j.at("packets").get<double>());
      }
      for (const auto& [key, packets] : v) cells[m.get<std::string>()][key][seed] = mean(packets);
    }
  }
  Json h;
  h["metric"] = "packets of one episode after n REINFORCE episodes from the initialisation after stream task i, "
                "mean over the held-out tasks";
  h["tasks"] = config.at("heldout").at("tasks");
  Json rows = Json::array();
  for (const auto& [method, by_key] : cells)
    for (const auto& [key, by_seed] : by_key) {
      std::vector<double> x;
      for (const auto& [seed, v] : by_seed) x.push_back(v);
      rows.push_back({{"method", method}, {"after_task", key.first}, {"episodes_n", key.second},
                      {"seeds", x.size()}, {"mean", r3(mean(x))}, {"std", r3(stddev(x))}});
    }
  h["rows"] = rows;
  Json paired = Json::array();
  if (cells.count("comps")) {
    for (const auto& [method, by_key] : cells) {
      if (method == "comps") continue;
      for (const auto& [key, by_seed] : by_key) {
        const auto c = cells["comps"].find(key);
        if (c == cells["comps"].end()) continue;
        std::vector<double> d;
        int wins = 0;
        for (const auto& [seed, v] : by_seed) {
          const auto it = c->second.find(seed);
          if (it == c->second.end()) continue;
          d.push_back(it->second - v);
          wins += it->second > v ? 1 : 0;
        }
        if (d.empty()) continue;
        paired.push_back({{"comparison", "comps_vs_" + method}, {"after_task", key.first}, {"episodes_n", key.second},
                          {"seeds", d.size()}, {"mean_difference", r3(mean(d))}, {"comps_wins", wins},
                          {"p_value_sign_flip", r3(signFlipPValue(d))}});
      }
    }
  }
  h["paired"] = paired;
  return h;
}

}  // namespace

double signFlipPValue(const std::vector<double>& d) {
  const std::size_t n = d.size();
  if (n == 0) return 1.0;
  const double observed = std::abs(std::accumulate(d.begin(), d.end(), 0.0));
  const double tol = 1e-12 * (1.0 + observed);
  std::uint64_t extreme = 0;
  std::uint64_t total = 0;
  if (n <= 20) {
    for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << n); ++mask) {
      double s = 0.0;
      for (std::size_t k = 0; k < n; ++k) s += ((mask >> k) & 1U) ? -d[k] : d[k];
      extreme += std::abs(s) >= observed - tol ? 1 : 0;
      ++total;
    }
  } else {
    Rng rng(12345);
    for (int r = 0; r < 200000; ++r) {
      double s = 0.0;
      for (std::size_t k = 0; k < n; ++k) s += rng.bernoulli(0.5) ? -d[k] : d[k];
      extreme += std::abs(s) >= observed - tol ? 1 : 0;
      ++total;
    }
  }
  return static_cast<double>(extreme) / static_cast<double>(total);
}

Json summarize(const fs::path& out, int skip) {
  const Json config = config::loadJsonFile((out / "config.json").string());
  const auto methods = config.at("experiment").at("methods");
  const auto seeds = config.at("experiment").at("seeds");
  Json s;
  s["name"] = config.at("name");
  s["tasks"] = config.at("experiment").at("tasks");
  s["episodes"] = config.at("experiment").at("episodes");
  s["skip_tasks"] = skip;
  s["metric"] = "mean packets per episode (over the N episodes of a task), averaged over tasks";
  // per method: per seed: per task mean packets
  std::map<std::string, std::map<std::uint64_t, std::vector<double>>> curves;
  std::map<std::string, std::vector<double>> wall, cpu, heldout_cpu;
  for (const auto& m : methods) {
    for (const auto& sd : seeds) {
      const fs::path folder = out / m.get<std::string>() / ("seed_" + std::to_string(sd.get<std::uint64_t>()));
      if (!fs::exists(folder / "done.json")) continue;
      curves[m.get<std::string>()][sd.get<std::uint64_t>()] = readTaskMeans(folder / "tasks.jsonl");
      const Json done = config::loadJsonFile((folder / "done.json").string());
      wall[m.get<std::string>()].push_back(done.value("seconds", 0.0));
      // Pairs run before the CPU time was recorded have none; the mean is over those that do.
      if (done.contains("cpu_seconds")) cpu[m.get<std::string>()].push_back(done["cpu_seconds"].get<double>());
      if (done.contains("heldout_cpu_seconds"))
        heldout_cpu[m.get<std::string>()].push_back(done["heldout_cpu_seconds"].get<double>());
    }
  }
  auto metric = [&](const std::vector<double>& per_task, int from) {
    if (static_cast<int>(per_task.size()) <= from) from = 0;
    return mean(std::vector<double>(per_task.begin() + from, per_task.end()));
  };
  Json table = Json::object();
  std::map<std::string, std::map<std::uint64_t, double>> late;  // metric over i >= skip, by seed
  for (const auto& [method, by_seed] : curves) {
    std::vector<double> all, from;
    for (const auto& [seed, per_task] : by_seed) {
      all.push_back(metric(per_task, 0));
      from.push_back(metric(per_task, skip));
      late[method][seed] = from.back();
    }
    Json row;
    row["seeds"] = by_seed.size();
    row["all_tasks"] = {{"mean", r3(mean(all))}, {"std", r3(stddev(all))}};
    row["tasks_from_skip"] = {{"mean", r3(mean(from))}, {"std", r3(stddev(from))}};
    row["wall_seconds_per_pair"] = r3(mean(wall[method]));
    // The pair's own thread: the stream's episodes and updates, without the held-out evaluation.
    row["cpu_seconds_per_pair"] = cpu[method].empty() ? Json(nullptr) : Json(r3(mean(cpu[method])));
    if (!heldout_cpu[method].empty()) row["heldout_cpu_seconds_per_pair"] = r3(mean(heldout_cpu[method]));
    // per task curve over seeds
    std::size_t K = 0;
    for (const auto& [seed, per_task] : by_seed) K = std::max(K, per_task.size());
    Json cm = Json::array(), cs = Json::array();
    for (std::size_t i = 0; i < K; ++i) {
      std::vector<double> v;
      for (const auto& [seed, per_task] : by_seed)
        if (i < per_task.size()) v.push_back(per_task[i]);
      cm.push_back(r3(mean(v)));
      cs.push_back(r3(stddev(v)));
    }
    row["curve_mean"] = cm;
    row["curve_std"] = cs;
    table[method] = row;
  }
  if (table.contains("greedy")) {
    const double g = table["greedy"]["tasks_from_skip"]["mean"].get<double>();
    for (auto& [method, row] : table.items())
      row["ratio_to_greedy"] = g > 0 ? Json(r3(row["tasks_from_skip"]["mean"].get<double>() / g)) : Json(nullptr);
  }
  s["methods"] = table;
  Json paired = Json::object();
  if (late.count("comps")) {
    for (const auto& [method, by_seed] : late) {
      if (method == "comps") continue;
      std::vector<double> d;
      int wins = 0;
      for (const auto& [seed, v] : by_seed) {
        const auto it = late["comps"].find(seed);
        if (it == late["comps"].end()) continue;
        d.push_back(it->second - v);
        wins += it->second > v ? 1 : 0;
      }
      if (d.empty()) continue;
      paired["comps_vs_" + method] = {{"seeds", d.size()},
                                      {"mean_difference", r3(mean(d))},
                                      {"std_difference", r3(stddev(d))},
                                      {"comps_wins", wins},
                                      {"p_value_sign_flip", r3(signFlipPValue(d))}};
    }
  }
  s["paired"] = paired;
  if (config.contains("heldout") && config["heldout"].value("tasks", 0) > 0) s["heldout"] = heldoutSummary(out, config);
  // Only an incomplete run (a cluster run with pairs still to do) has this key.
  if (Json missing = missingPairs(out); !missing.empty()) s["missing_pairs"] = missing;
  return s;
}

void writeSummary(const fs::path& out, int skip) {
  const Json s = summarize(out, skip);
  writeFileAtomic(out / "summary.json", s.dump(2) + "\n");
  std::ostringstream md;
  md << "| method | seeds | packets/episode, tasks i >= " << skip
     << " | all tasks | ratio to greedy | wall s/pair | CPU s/pair |\n";
  md << "|---|---|---|---|---|---|---|\n";
  for (const auto& [method, row] : s["methods"].items()) {
    char line[256];
    const Json ratio = row.value("ratio_to_greedy", Json(nullptr));
    const Json cpu = row.value("cpu_seconds_per_pair", Json(nullptr));
    char cpu_cell[32] = "-";
    if (cpu.is_number()) std::snprintf(cpu_cell, sizeof cpu_cell, "%.1f", cpu.get<double>());
    std::snprintf(line, sizeof line, "| %s | %d | %.2f +- %.2f | %.2f +- %.2f | %s | %.1f | %s |\n", method.c_str(),
                  row["seeds"].get<int>(), row["tasks_from_skip"]["mean"].get<double>(),
                  row["tasks_from_skip"]["std"].get<double>(), row["all_tasks"]["mean"].get<double>(),
                  row["all_tasks"]["std"].get<double>(), ratio.is_number() ? std::to_string(ratio.get<double>()).substr(0, 5).c_str() : "-",
                  row["wall_seconds_per_pair"].get<double>(),
                  cpu_cell);
    md << line;
  }
  if (!s["paired"].empty()) {
    md << "\n| comparison (tasks i >= " << skip << ") | mean difference | std | CoMPS wins | sign-flip p |\n|---|---|---|---|---|\n";
    for (const auto& [name, p] : s["paired"].items()) {
      char line[256];
      std::snprintf(line, sizeof line, "| %s | %+.2f | %.2f | %d/%d | %.4f |\n", name.c_str(),
                    p["mean_difference"].get<double>(), p["std_difference"].get<double>(), p["comps_wins"].get<int>(),
                    p["seeds"].get<int>(), p["p_value_sign_flip"].get<double>());
      md << line;
    }
  }
  if (s.contains("heldout")) {
    const Json& h = s["heldout"];
    md << "\nPackets after n episodes on unseen tasks (" << h["tasks"].get<int>()
       << " held-out tasks, mean over them; mean +- std over seeds):\n\n"
       << "| method | after task i | n | seeds | packets |\n|---|---|---|---|---|\n";
    for (const auto& r : h["rows"]) {
      char line[256];
      std::snprintf(line, sizeof line, "| %s | %d | %d | %d | %.2f +- %.2f |\n", r["method"].get<std::string>().c_str(),
                    r["after_task"].get<int>(), r["episodes_n"].get<int>(), r["seeds"].get<int>(),
                    r["mean"].get<double>(), r["std"].get<double>());
      md << line;
    }
    if (!h["paired"].empty()) {
      md << "\n| held-out comparison | after task i | n | mean difference | CoMPS wins | sign-flip p |\n"
         << "|---|---|---|---|---|---|\n";
      for (const auto& p : h["paired"]) {
        char line[256];
        std::snprintf(line, sizeof line, "| %s | %d | %d | %+.2f | %d/%d | %.4f |\n",
                      p["comparison"].get<std::string>().c_str(), p["after_task"].get<int>(),
                      p["episodes_n"].get<int>(), p["mean_difference"].get<double>(), p["comps_wins"].get<int>(),
                      p["seeds"].get<int>(), p["p_value_sign_flip"].get<double>());
        md << line;
      }
    }
  }
  if (s.contains("missing_pairs")) {
    md << "\nIncomplete: " << s["missing_pairs"].size() << " pairs missing:";
    for (const auto& p : s["missing_pairs"]) md << " " << pairLabel(p) << ";";
    md << "\n";
  }
  writeFileAtomic(out / "summary.md", md.str());
}

}  // namespace uabs::service
