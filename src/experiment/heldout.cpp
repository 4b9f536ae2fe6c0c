// The held-out evaluation (heldout.hpp): held-out tasks from the stream's task kind with
// another seed, few-shot REINFORCE from each learner's next initialisation.

#include "uabs/experiment/heldout.hpp"

#include <algorithm>
#include <numeric>
#include <ostream>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/env/fleet_env.hpp"
#include "uabs/env/uabs_env.hpp"
#include "uabs/learn/adaptation.hpp"
#include "uabs/learn/method_registry.hpp"
#include "uabs/runner/setup.hpp"

namespace uabs::experiment {

using namespace uabs::runner;  // the runner layer (one namespace down)

namespace fs = std::filesystem;

namespace {
constexpr int kHeldoutIndexBase = 1000000;  // seeds of held-out task h: those of "task" kHeldoutIndexBase + h

/// Calls adapt(h, task, run) for every held-out task h, `run` (TaskRun or FleetTaskRun) on
/// the task's own environment (UabsEnv or FleetEnv) with the seeds of "task"
/// kHeldoutIndexBase + h.
template <class Env, class Run, class F>
void eachHeldoutTask(const tasks::TaskStream& stream, std::uint64_t seed, const env::StateEncoder& encoder, F&& adapt) {
  for (int h = 0; h < stream.size(); ++h) {
    const tasks::TaskInstance task = stream.task(h);
    const auto traffic = task.traffic->make();
    Env env(task.params, *traffic);
    Run run;
    run.index = kHeldoutIndexBase + h;
    run.env = &env;
    run.encoder = &encoder;
    run.seed = seed;
    run.traffic_seed = [&task](int n) { return task.trafficSeed(n); };
    adapt(h, task, run);
  }
}
}

HeldoutEvaluation::HeldoutEvaluation(HeldoutConfig config, std::string name, fs::path folder,
                                     std::unique_ptr<tasks::TaskStream> stream)
    : config_(std::move(config)), name_(std::move(name)), folder_(std::move(folder)), stream_(std::move(stream)) {}

std::unique_ptr<HeldoutEvaluation> HeldoutEvaluation::make(const ExperimentConfig& config, const fs::path& out) {
  const HeldoutConfig& h = config.heldout;
  if (h.tasks <= 0) return nullptr;
  if (h.after.back() >= config.experiment.tasks)
    throw ConfigError("", "heldout.after", "stream position " + std::to_string(h.after.back()) +
                                               " is past the last task (experiment.tasks = " +
                                               std::to_string(config.experiment.tasks) + ")");
  ExperimentConfig c = config;
  const fs::path folder = fs::absolute(out) / "heldout";
  if (c.scenario.kind == "sumo" && c.scenario.sumo) {
    auto& s = *c.scenario.sumo;
    if (h.seed == s.seed)
      throw ConfigError("", "heldout.seed", "must differ from scenario.sumo.seed (the stream's tasks would come back)");
    s.seed = h.seed;
    // Never the stream's task file or traces: the held-out tasks' own, in <out>/heldout/.
    s.tasks_file = s.ground_users == traffic::GroundUsers::Synthetic ? (folder / "sumo_tasks.json").string() : "";
    if (s.traffic.mode == traffic::TrafficMode::Replay) s.traffic.trace_dir = (folder / "traces").string();
    makeDirectories(folder);
  }
  c.experiment.tasks = h.tasks;  // k = M
  auto stream = makeTaskStream(c, folder);
  return std::unique_ptr<HeldoutEvaluation>(new HeldoutEvaluation(h, config.name, folder, std::move(stream)));
}

void HeldoutEvaluation::prepare(std::ostream* progress, const std::atomic<bool>* stop) const {
  const int episodes = config_.episodes.back() + 1;  // adaptation episodes 0..n-1 and evaluation n share traffic n
  makeDirectories(folder_);
  writeFileAtomic(folder_ / "tasks.json", tasks::streamDescription(*stream_).dump(2) + "\n");
  for (int h = 0; h < stream_->size(); ++h) {
    if (stop != nullptr && stop->load()) return;
    if (progress != nullptr && stream_->task(h).kind == "sumo")
      *progress << "[" << name_ << "] preparing traffic of held-out task " << h + 1 << "/" << stream_->size() << "\n";
    stream_->prepare(h, episodes);
  }
}

void HeldoutEvaluation::afterTask(int i, const learn::Method& method, std::uint64_t seed,
                                  const env::StateEncoder& encoder, JsonlWriter& log) const {
  if (!learn::isLearner(method.name())) return;
  if (std::find(config_.after.begin(), config_.after.end(), i) == config_.after.end()) return;
  const learn::MethodSetup& setup = method.setup();
  Eigen::VectorXd theta0;
  if (auto next = method.nextInitialisation()) {
    theta0 = *next;
  } else {  // conventional RL: the fresh theta it draws for task i + 1
    const policy::MlpPolicy policy(setup.input_dim, env::kNumActions, setup.policy);
    theta0 = learn::freshInitialisation(policy, setup.seed, i + 1);
  }
  eachHeldoutTask<env::UabsEnv, learn::TaskRun>(
      *stream_, seed, encoder, [&](int h, const tasks::TaskInstance& task, const learn::TaskRun& run) {
        const std::vector<double> packets = learn::adaptAndEvaluate(setup, theta0, run, config_.episodes);
        for (std::size_t k = 0; k < packets.size(); ++k) log.write(line(method.name(), seed, i, h, task.id, k, packets[k]));
      });
}

void HeldoutEvaluation::afterFleetTask(int i, const learn::FleetLearner& fleet, const learn::MethodSetup& setup,
                                       std::uint64_t seed, const env::StateEncoder& encoder, JsonlWriter& log) const {
  if (!fleet.learns()) return;
  if (std::find(config_.after.begin(), config_.after.end(), i) == config_.after.end()) return;
  const std::vector<Eigen::VectorXd> thetas0 = fleet.deployable(false);  // theta_{u,i+1}^0
  eachHeldoutTask<env::FleetEnv, learn::FleetTaskRun>(
      *stream_, seed, encoder, [&](int h, const tasks::TaskInstance& task, const learn::FleetTaskRun& run) {
        const auto per_uabs = learn::adaptFleetAndEvaluate(setup, thetas0, run, config_.episodes);
        for (std::size_t k = 0; k < per_uabs.size(); ++k) {
          const double fleet_packets = std::accumulate(per_uabs[k].begin(), per_uabs[k].end(), 0.0);
          config::Json j = line(fleet.method(), seed, i, h, task.id, k, fleet_packets);
          j["uabs"] = per_uabs[k];
          log.write(j);
        }
      });
}

config::Json HeldoutEvaluation::line(const std::string& method, std::uint64_t seed, int i, int h,
                                     const std::string& id, std::size_t k, double packets) const {
  return config::Json{{"method", method},      {"seed", seed},
                      {"after_task", i},       {"heldout_task", h},
                      {"heldout_id", id},      {"episodes_n", config_.episodes[k]},
                      {"packets", packets}};
}

}  // namespace uabs::experiment
