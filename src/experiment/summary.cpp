#include "uabs/experiment/summary.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <ostream>
#include <sstream>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/experiment/experiment_pairs.hpp"
#include "uabs/learn/method_registry.hpp"

namespace uabs::experiment {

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

using BySeed = std::map<std::uint64_t, double>;  // seed -> a pair's value

/// The baseline's values against another method's, paired by seed: the differences
/// (baseline minus other) and how many seeds the baseline wins.
struct PairedSeeds {
  std::vector<double> differences;
  int wins = 0;
};
PairedSeeds pairBySeed(const BySeed& baseline, const BySeed& other) {
  PairedSeeds p;
  for (const auto& [seed, v] : other) {
    const auto it = baseline.find(seed);
    if (it == baseline.end()) continue;
    p.differences.push_back(it->second - v);
    p.wins += it->second > v ? 1 : 0;
  }
  return p;
}

/// The held-out evaluation (heldout.hpp), only when it is enabled: per method, stream
/// position i and n, the mean over held-out tasks of the packets after n episodes
/// (mean +- std over seeds), and the baseline against each other learner, paired by seed.
Json heldoutSummary(const fs::path& out, const Json& config, const std::string& baseline) {
  std::map<std::string, std::map<std::pair<int, int>, BySeed>> cells;  // mean over held-out tasks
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
  if (cells.count(baseline)) {
    for (const auto& [method, by_key] : cells) {
      if (method == baseline) continue;
      for (const auto& [key, by_seed] : by_key) {
        const auto c = cells[baseline].find(key);
        if (c == cells[baseline].end()) continue;
        const PairedSeeds p = pairBySeed(c->second, by_seed);
        if (p.differences.empty()) continue;
        paired.push_back({{"comparison", baseline + "_vs_" + method}, {"after_task", key.first},
                          {"episodes_n", key.second}, {"seeds", p.differences.size()},
                          {"mean_difference", r3(mean(p.differences))}, {baseline + "_wins", p.wins},
                          {"p_value_sign_flip", r3(signFlipPValue(p.differences))}});
      }
    }
  }
  h["paired"] = paired;
  return h;
}

/// What the finished pairs of a run hold: per method and seed the mean packets of every
/// task (tasks.jsonl), per method the pairs' wall and CPU times (done.json).
struct PairResults {
  std::map<std::string, std::map<std::uint64_t, std::vector<double>>> curves;
  std::map<std::string, std::vector<double>> wall, cpu, heldout_cpu;
};

PairResults readPairs(const fs::path& out, const Json& config) {
  PairResults r;
  for (const auto& m : config.at("experiment").at("methods")) {
    for (const auto& sd : config.at("experiment").at("seeds")) {
      const std::string method = m.get<std::string>();
      const fs::path folder = out / method / ("seed_" + std::to_string(sd.get<std::uint64_t>()));
      if (!fs::exists(folder / "done.json")) continue;
      r.curves[method][sd.get<std::uint64_t>()] = readTaskMeans(folder / "tasks.jsonl");
      const Json done = config::loadJsonFile((folder / "done.json").string());
      r.wall[method].push_back(done.value("seconds", 0.0));
      // Pairs run before the CPU time was recorded have none; the mean is over those that do.
      if (done.contains("cpu_seconds")) r.cpu[method].push_back(done["cpu_seconds"].get<double>());
      if (done.contains("heldout_cpu_seconds")) r.heldout_cpu[method].push_back(done["heldout_cpu_seconds"].get<double>());
    }
  }
  return r;
}

/// The mean of a pair's per-task means over tasks i >= from (all tasks when there are
/// not more than `from`).
double fromTask(const std::vector<double>& per_task, int from) {
  if (static_cast<int>(per_task.size()) <= from) from = 0;
  return mean(std::vector<double>(per_task.begin() + from, per_task.end()));
}

/// A method's row of the table: the metric over all tasks and over tasks i >= skip (mean
/// +- std over seeds), the times per pair, the per-task curve over seeds. `late` gets
/// each seed's metric over i >= skip.
Json methodRow(const std::string& method, const std::map<std::uint64_t, std::vector<double>>& by_seed,
               const PairResults& pairs, int skip, BySeed& late) {
  std::vector<double> all, from;
  for (const auto& [seed, per_task] : by_seed) {
    all.push_back(fromTask(per_task, 0));
    from.push_back(fromTask(per_task, skip));
    late[seed] = from.back();
  }
  auto times = [&](const std::map<std::string, std::vector<double>>& t) {
    const auto it = t.find(method);
    return it == t.end() ? std::vector<double>{} : it->second;
  };
  const std::vector<double> cpu = times(pairs.cpu), heldout_cpu = times(pairs.heldout_cpu);
  Json row;
  row["seeds"] = by_seed.size();
  row["all_tasks"] = {{"mean", r3(mean(all))}, {"std", r3(stddev(all))}};
  row["tasks_from_skip"] = {{"mean", r3(mean(from))}, {"std", r3(stddev(from))}};
  row["wall_seconds_per_pair"] = r3(mean(times(pairs.wall)));
  // The pair's own thread: the stream's episodes and updates, without the held-out evaluation.
  row["cpu_seconds_per_pair"] = cpu.empty() ? Json(nullptr) : Json(r3(mean(cpu)));
  if (!heldout_cpu.empty()) row["heldout_cpu_seconds_per_pair"] = r3(mean(heldout_cpu));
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
  return row;
}

/// The baseline against every other method over tasks i >= skip, paired by seed.
Json pairedSummary(const std::map<std::string, BySeed>& late, const std::string& baseline) {
  Json paired = Json::object();
  const auto base = late.find(baseline);
  if (base == late.end()) return paired;
  for (const auto& [method, by_seed] : late) {
    if (method == baseline) continue;
    const PairedSeeds p = pairBySeed(base->second, by_seed);
    if (p.differences.empty()) continue;
    paired[baseline + "_vs_" + method] = {{"seeds", p.differences.size()},
                                          {"mean_difference", r3(mean(p.differences))},
                                          {"std_difference", r3(stddev(p.differences))},
                                          {baseline + "_wins", p.wins},
                                          {"p_value_sign_flip", r3(signFlipPValue(p.differences))}};
  }
  return paired;
}

/// The method the summary compares the others with (experiment.baseline; folders from
/// before the key: comps).
std::string baselineOf(const Json& config) { return config.at("experiment").value("baseline", std::string("comps")); }

/// The summary of a run folder whose configuration is `config`.
Json summarizeRun(const fs::path& out, const Json& config, int skip) {
  Json s;
  s["name"] = config.at("name");
  s["tasks"] = config.at("experiment").at("tasks");
  s["episodes"] = config.at("experiment").at("episodes");
  s["skip_tasks"] = skip;
  s["metric"] = "mean packets per episode (over the N episodes of a task), averaged over tasks";
  const PairResults pairs = readPairs(out, config);
  Json table = Json::object();
  std::map<std::string, BySeed> late;  // metric over i >= skip, by seed
  for (const auto& [method, by_seed] : pairs.curves) table[method] = methodRow(method, by_seed, pairs, skip, late[method]);
  if (table.contains("greedy")) {
    const double g = table["greedy"]["tasks_from_skip"]["mean"].get<double>();
    for (auto& [method, row] : table.items())
      row["ratio_to_greedy"] = g > 0 ? Json(r3(row["tasks_from_skip"]["mean"].get<double>() / g)) : Json(nullptr);
  }
  s["methods"] = table;
  const std::string baseline = baselineOf(config);
  s["paired"] = pairedSummary(late, baseline);
  if (config.contains("heldout") && config["heldout"].value("tasks", 0) > 0)
    s["heldout"] = heldoutSummary(out, config, baseline);
  // Only an incomplete run (a cluster run with pairs still to do) has this key.
  if (Json missing = missingPairs(out); !missing.empty()) s["missing_pairs"] = missing;
  return s;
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
  return summarizeRun(out, config::loadJsonFile((out / "config.json").string()), skip);
}

namespace {

/// The baseline in table headings: its registry label without the parenthesis ("CoMPS
/// (meta-RL)" -> "CoMPS"), else its name.
std::string baselineHeading(const std::string& baseline) {
  const learn::MethodInfo* m = learn::findMethod(baseline);
  if (m == nullptr) return baseline;
  return m->label.substr(0, m->label.find(" ("));
}

void methodsTable(std::ostream& md, const Json& s, int skip) {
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
                  row["all_tasks"]["std"].get<double>(),
                  ratio.is_number() ? std::to_string(ratio.get<double>()).substr(0, 5).c_str() : "-",
                  row["wall_seconds_per_pair"].get<double>(), cpu_cell);
    md << line;
  }
}

void pairedTable(std::ostream& md, const Json& paired, int skip, const std::string& baseline) {
  if (paired.empty()) return;
  md << "\n| comparison (tasks i >= " << skip << ") | mean difference | std | " << baselineHeading(baseline)
     << " wins | sign-flip p |\n|---|---|---|---|---|\n";
  for (const auto& [name, p] : paired.items()) {
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %+.2f | %.2f | %d/%d | %.4f |\n", name.c_str(),
                  p["mean_difference"].get<double>(), p["std_difference"].get<double>(),
                  p[baseline + "_wins"].get<int>(), p["seeds"].get<int>(), p["p_value_sign_flip"].get<double>());
    md << line;
  }
}

void heldoutTables(std::ostream& md, const Json& h, const std::string& baseline) {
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
  if (h["paired"].empty()) return;
  md << "\n| held-out comparison | after task i | n | mean difference | " << baselineHeading(baseline)
     << " wins | sign-flip p |\n"
     << "|---|---|---|---|---|---|\n";
  for (const auto& p : h["paired"]) {
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %d | %d | %+.2f | %d/%d | %.4f |\n",
                  p["comparison"].get<std::string>().c_str(), p["after_task"].get<int>(), p["episodes_n"].get<int>(),
                  p["mean_difference"].get<double>(), p[baseline + "_wins"].get<int>(), p["seeds"].get<int>(),
                  p["p_value_sign_flip"].get<double>());
    md << line;
  }
}

}  // namespace

void writeSummary(const fs::path& out, int skip) {
  const Json config = config::loadJsonFile((out / "config.json").string());
  const std::string baseline = baselineOf(config);
  const Json s = summarizeRun(out, config, skip);
  writeFileAtomic(out / "summary.json", s.dump(2) + "\n");
  std::ostringstream md;
  methodsTable(md, s, skip);
  pairedTable(md, s["paired"], skip, baseline);
  if (s.contains("heldout")) heldoutTables(md, s["heldout"], baseline);
  if (s.contains("missing_pairs")) {
    md << "\nIncomplete: " << s["missing_pairs"].size() << " pairs missing:";
    for (const auto& p : s["missing_pairs"]) md << " " << pairLabel(p) << ";";
    md << "\n";
  }
  writeFileAtomic(out / "summary.md", md.str());
}

}  // namespace uabs::experiment
