// A fleet's window methods (window_methods.hpp; fleet.size = U > 1): the window replayed by
// every method's fleet, each learner's fleet adapted on it (learn::FleetLearner through
// runner::FleetTaskRunner, as `uabs experiment` flies a fleet task).
#include "fleet_set.hpp"
#include "set_methods.hpp"
#include "uabs/env/fleet_env.hpp"
#include "uabs/runner/fleet_task_runner.hpp"
#include "uabs/runner/run_logs.hpp"
#include "uabs/runner/setup.hpp"
#include "uabs/traffic/trace.hpp"

namespace uabs::live {

namespace {

using config::Json;

class FleetMethods final : public SetMethods<FleetSet, FleetFlying, runner::FleetTaskRunner> {
 public:
  using SetMethods::SetMethods;

  std::optional<Json> learn(const WindowTask& w, const tasks::TaskInstance& task, int& flew_version) override {
    const FleetFlying& flew = history_.at(w.policy_version);
    flew_version = flew.version;
    Json methods = replay(flew, w, task.params);
    for (std::size_t k = 0; k < set_->size(); ++k) {
      if (!runners_[k]) continue;
      auto& m = set_->at(k);
      const runner::FleetTaskResult r =
          runners_[k]->run(m, task, encoder_, seed_, m.method() + " window " + std::to_string(w.window));
      const learn::FleetTaskOutcome& out = r.outcome;
      if (out.aborted) return std::nullopt;
      const auto& fleet = out.fleet_packets;
      auto& line = methods[m.method()];
      line["learned"] = Json{{"mean_packets", runner::round3(out.meanPackets())},
                             {"last_packets", fleet.empty() ? 0.0 : fleet.back()},
                             {"seconds", runner::round3(out.seconds)},
                             {"bytes_exchanged", out.bytes_exchanged}};
      for (const auto& [key, value] : out.extras.items()) line[key] = runner::roundedJson(value);
    }
    return methods;
  }

 private:
  std::string methodName(std::size_t k) const override { return set_->at(k).method(); }
  std::unique_ptr<runner::FleetTaskRunner> makeRunner(runner::TaskRunnerOptions o) const override {
    return std::make_unique<runner::FleetTaskRunner>(std::move(o), config_.reinforce.discount);
  }

  /// Every method's fleet on the window: {packets, coverage, uabs: packets per UABS} per method.
  Json replay(const FleetFlying& flying, const WindowTask& w, const env::TaskParams& params) const {
    traffic::TraceReplay traffic(w.trace);  // one replay for every method
    env::FleetEnv env(params, traffic);
    Json methods = Json::object();
    for (std::size_t k = 0; k < set_->size(); ++k) {
      const auto actor = set_->actor(k, flying, config_.live.argmax);
      const std::vector<env::Experience> e = env::runFleetEpisode(env, encoder_, *actor, w.seeds);
      double packets = 0.0;
      Json uabs = Json::array();
      for (const auto& x : e) {
        packets += x.packets();
        uabs.push_back(x.packets());
      }
      methods[set_->at(k).method()] =
          Json{{"packets", packets}, {"coverage", runner::round3(env::fleetServedRatio(e))}, {"uabs", uabs}};
    }
    return methods;
  }
};

}  // namespace

std::unique_ptr<WindowMethods> fleetMethods(const runner::ExperimentConfig& config, std::uint64_t seed,
                                            const env::StateEncoder& encoder,
                                            const std::filesystem::path& store_folder) {
  return std::make_unique<FleetMethods>(config, seed, encoder,
                                        std::make_unique<FleetSet>(config, seed, encoder.dim(), store_folder));
}

}  // namespace uabs::live
