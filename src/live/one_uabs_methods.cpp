// One UABS's window methods (window_methods.hpp): the window replayed by every method's
// policy on the paper's environment, each learner adapted on it as `uabs experiment`
// flies a task (runner::TaskRunner).
#include "learner_set.hpp"
#include "set_methods.hpp"
#include "uabs/runner/run_logs.hpp"
#include "uabs/runner/setup.hpp"
#include "uabs/runner/task_runner.hpp"
#include "uabs/traffic/trace.hpp"

namespace uabs::live {

namespace {

using config::Json;

class OneUabsMethods final : public SetMethods<LearnerSet, Flying, runner::TaskRunner> {
 public:
  using SetMethods::SetMethods;

  std::optional<Json> learn(const WindowTask& w, const tasks::TaskInstance& task, int& flew_version) override {
    const Flying& flew = history_.at(w.policy_version);
    flew_version = flew.version;
    Json methods = replay(flew, w, task.params);
    for (std::size_t k = 0; k < set_->size(); ++k) {
      if (!runners_[k]) continue;
      auto& m = set_->at(k);
      const auto out = runners_[k]->run(m, task, encoder_, seed_, m.name() + " window " + std::to_string(w.window));
      if (out.aborted) return std::nullopt;
      auto& line = methods[m.name()];
      line["learned"] = Json{{"mean_packets", runner::round3(out.meanPackets())},
                             {"last_packets", out.packets.empty() ? 0.0 : out.packets.back()},
                             {"seconds", runner::round3(out.seconds)}};
      for (const auto& [key, value] : out.extras.items()) line[key] = runner::roundedJson(value);
    }
    return methods;
  }

 private:
  std::string methodName(std::size_t k) const override { return set_->at(k).name(); }
  std::unique_ptr<runner::TaskRunner> makeRunner(runner::TaskRunnerOptions o) const override {
    return std::make_unique<runner::TaskRunner>(std::move(o));
  }

  /// Every method's flying policy on the window: {packets, coverage} per method.
  Json replay(const Flying& flying, const WindowTask& w, const env::TaskParams& params) const {
    traffic::TraceReplay traffic(w.trace);  // one replay for every method: its frames are prepared once
    env::UabsEnv env(params, traffic);
    Json methods = Json::object();
    for (std::size_t k = 0; k < set_->size(); ++k) {
      const auto actor = set_->actor(k, flying, config_.live.argmax);
      const env::Experience e = env::runEpisode(env, encoder_, *actor, w.seeds);
      methods[set_->at(k).name()] = Json{{"packets", e.packets()}, {"coverage", runner::round3(e.coverageRatio())}};
    }
    return methods;
  }
};

}  // namespace

std::unique_ptr<WindowMethods> oneUabsMethods(const runner::ExperimentConfig& config, std::uint64_t seed,
                                              const env::StateEncoder& encoder,
                                              const std::filesystem::path& store_folder) {
  return std::make_unique<OneUabsMethods>(config, seed, encoder,
                                          std::make_unique<LearnerSet>(config, seed, encoder.dim(), store_folder));
}

}  // namespace uabs::live
