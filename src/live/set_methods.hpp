#pragma once
// Internal to `uabs live`: what WindowMethods (window_methods.hpp) does alike for one UABS
// and a fleet, over a learner set `Set` (LearnerSet or FleetSet) whose flying parameters
// are `F` (Flying or FleetFlying) and whose learners adapt through `Runner`
// (runner::TaskRunner or runner::FleetTaskRunner). The replay and the adaptation of a window
// are the derived class's (one_uabs_methods.cpp, fleet_methods.cpp).

#include <string>
#include <vector>

#include "uabs/runner/setup.hpp"
#include "uabs/runner/task_runner.hpp"
#include "window_methods.hpp"

namespace uabs::live {

template <class Set, class F, class Runner>
class SetMethods : public WindowMethods {
 public:
  SetMethods(const runner::ExperimentConfig& config, std::uint64_t seed, const env::StateEncoder& encoder,
             std::unique_ptr<Set> set)
      : config_(config), seed_(seed), encoder_(encoder), set_(std::move(set)) {}

  learn::Method& state() override { return *set_; }

  std::unique_ptr<DeployedPolicy> loadedPolicy() const override {
    return deployedPolicy(set_->actor(0, set_->loaded(), config_.live.argmax));
  }

  void start(int learned, const std::filesystem::path& logs, const std::atomic<bool>* abandon) override {
    F f = set_->loaded();  // what the checkpoint flew (the set saves the same until a window is learned)
    f.version = learned;
    history_.add(learned, std::move(f), learned);
    for (std::size_t k = 0; k < set_->size(); ++k) {
      if (!set_->learns(k)) {
        runners_.push_back(nullptr);
        continue;
      }
      runner::TaskRunnerOptions o =
          runner::taskRunnerOptions(config_, runner::Command::Live, logs, {methodName(k), seed_, ""});
      o.stop = abandon;
      runners_.push_back(makeRunner(std::move(o)));
    }
  }

  config::Json exchange(RankExchange& exchange, int window) override { return exchange.exchange(window, *set_); }

  HandedOver handOver(int i, const WindowTask& w, const std::filesystem::path& state) override {
    F next = set_->flying(i + 1, config_.live.handover);
    set_->setFlying(next);
    HandedOver out;
    out.checkpoint =
        service::commitCheckpoint(state, *set_, i + 1, i + 1, w.window, "window-" + std::to_string(w.window));
    out.policy = deployedPolicy(set_->actor(0, next, config_.live.argmax));
    history_.add(i + 1, std::move(next), w.policy_version);
    return out;
  }

 protected:
  /// Method k's name in the logs.
  virtual std::string methodName(std::size_t k) const = 0;
  virtual std::unique_ptr<Runner> makeRunner(runner::TaskRunnerOptions options) const = 0;

  const runner::ExperimentConfig& config_;
  const std::uint64_t seed_;
  const env::StateEncoder& encoder_;
  std::unique_ptr<Set> set_;
  std::vector<std::unique_ptr<Runner>> runners_;  ///< per method; null: a reference method
  FlyingHistory<F> history_;
};

}  // namespace uabs::live
