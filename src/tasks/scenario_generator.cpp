// The --scenario generator of `uabs serve`: the urban task distribution on one scenario,
// in chunks of 50 tasks (task g is task g % 50 of chunk g / 50, seeded
// deriveSeed(seed, chunk)), each chunk generated once and kept in the work folder.

#include <filesystem>

#include "sumo_task.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/core/rng.hpp"

namespace uabs::tasks {

namespace {

namespace fs = std::filesystem;

class ScenarioGenerator final : public TaskStream {
 public:
  ScenarioGenerator(const env::TaskParams& task, const ScenarioConfig* service, std::string scenario, long long tasks,
                    std::uint64_t seed, fs::path work, bool gui, double realtime)
      : task_(task),
        base_(sumoFileStreamBase(service)),
        scenario_(std::move(scenario)),
        tasks_(tasks),
        seed_(seed),
        work_(std::move(work)) {
    options_.gui = gui;
    options_.realtime = realtime;
  }
  int size() const override { return tasks_ < 0 ? 1000000000 : static_cast<int>(tasks_); }
  TaskInstance task(int g) const override {
    constexpr int kChunk = 50;
    const int chunk = g / kChunk;
    traffic::SumoTaskStreamConfig stream = base_;  // the service's SUMO settings and task distribution
    (isNetFile(scenario_) ? stream.traffic.sumo.net_file : stream.traffic.sumo.sumocfg) = scenario_;
    stream.k = kChunk;
    stream.seed = deriveSeed(seed_, static_cast<std::uint64_t>(chunk));
    if (!stream.area_size) stream.area_size = kPaperArea;
    stream.tasks_file = (work_ / ("generator-chunk-" + std::to_string(chunk) + ".json")).string();
    if (stream.traffic.sumo.output_dir.empty()) stream.traffic.sumo.output_dir = (work_ / "sumo").string();
    makeDirectories(work_);
    const auto all = traffic::makeSumoTaskStream(stream);
    TaskInstance t = sumoTaskInstance(all.at(static_cast<std::size_t>(g % kChunk)), task_, options_);
    t.id = fs::path(scenario_).filename().string() + "-" + std::to_string(g);
    t.details["scenario"] = scenario_;
    t.details["generator_index"] = g;
    return t;
  }

 private:
  env::TaskParams task_;
  traffic::SumoTaskStreamConfig base_;
  std::string scenario_;
  long long tasks_;
  std::uint64_t seed_;
  fs::path work_;
  SumoTaskOptions options_;
};

}  // namespace

std::unique_ptr<TaskStream> makeScenarioGenerator(const env::TaskParams& task, const ScenarioConfig* service,
                                                  const std::string& scenario, long long tasks, std::uint64_t seed,
                                                  const fs::path& work, bool gui, double realtime) {
  if (!fs::exists(scenario)) throw ConfigError("--scenario", "", "no such file: " + scenario);
  std::unique_ptr<TaskStream> g = std::make_unique<ScenarioGenerator>(task, service, fs::absolute(scenario).string(),
                                                                      tasks, seed, work, gui, realtime);
  return task.fleet.size > 1 ? withFleet(std::move(g)) : std::move(g);
}

}  // namespace uabs::tasks
