// Task kind "toy": the toy example of Section IV-A, as a spool file and as the stream of
// clockwise and counter-clockwise tasks alternating (env/toy.hpp has the geometry).

#include "uabs/core/error.hpp"
#include "uabs/env/toy.hpp"
#include "uabs/tasks/task_kinds.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace uabs::tasks {

namespace {

using config::Json;

struct ToyTaskFile {
  std::string kind;
  std::string id;
  Json task;
  bool clockwise = true;
  std::optional<env::ToyConfig> toy;

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("kind", kind, any(), "toy");
    v("id", id, any(), "task name in the logs");
    v("task", task, any(), "partial task parameters over the service's");
    v("clockwise", clockwise, any(), "GUEs go clockwise (true) or counter-clockwise");
    v("toy", toy, any(), "toy GUEs; null = the service configuration's scenario.toy");
  }
  template <class R>
  void validate(const R& r) const {
    if (!task.is_null() && !task.is_object()) r.failField("task", "expected a JSON object");
  }
};

/// A toy task over `params` with its traffic factory.
TaskInstance toyTask(const env::ToyConfig& toy, const env::TaskParams& params, bool clockwise,
                     std::shared_ptr<const traffic::TrafficFactory> traffic) {
  TaskInstance t;
  t.kind = "toy";
  t.id = clockwise ? "toy-clockwise" : "toy-counterclockwise";
  t.params = params;
  t.ground_users = static_cast<int>(toy.start_steps.size());
  t.traffic = std::move(traffic);
  t.fixed_traffic = true;
  t.traffic_seed = 0;
  t.details = {{"direction", clockwise ? "clockwise" : "counterclockwise"}};
  return t;
}

std::shared_ptr<const traffic::TrafficFactory> toyTraffic(const env::ToyConfig& toy, const env::TaskParams& params, bool clockwise) {
  return std::make_shared<traffic::ScriptedTrafficFactory>(env::toyVehicles(toy, params.area, clockwise), params.step_s);
}

/// The toy stream: task i is clockwise for even i, counter-clockwise for odd i.
class ToyTaskStream final : public TaskStream {
 public:
  ToyTaskStream(env::ToyConfig toy, env::TaskParams params, int tasks)
      : toy_(std::move(toy)),
        params_(std::move(params)),
        tasks_(tasks),
        clockwise_(toyTraffic(toy_, params_, true)),
        counter_clockwise_(toyTraffic(toy_, params_, false)) {}
  int size() const override { return tasks_; }
  TaskInstance task(int i) const override {
    const bool cw = env::toyClockwise(i);
    TaskInstance t = toyTask(toy_, params_, cw, cw ? clockwise_ : counter_clockwise_);
    t.index = i;
    return t;
  }

 private:
  env::ToyConfig toy_;
  env::TaskParams params_;
  int tasks_;
  std::shared_ptr<const traffic::TrafficFactory> clockwise_;
  std::shared_ptr<const traffic::TrafficFactory> counter_clockwise_;
};

TaskInstance loadToy(const TaskFileContext& c, const Json* body) {
  if (body == nullptr) throw ConfigError(c.file.string(), "", "a toy task is a JSON file");
  ToyTaskFile f;
  config::readConfig(*body, f, c.name);
  const env::ToyConfig toy = f.toy.value_or(c.scenario->toy);
  const env::TaskParams params = taskParamsFrom(*c.task, f.task, c.name);
  TaskInstance t = toyTask(toy, params, f.clockwise, toyTraffic(toy, params, f.clockwise));
  t.id = f.id.empty() ? c.name : f.id;
  return t;
}

std::unique_ptr<TaskStream> toyStream(const StreamContext& c) {
  return std::make_unique<ToyTaskStream>(c.scenario->toy, *c.task, c.tasks);
}

}  // namespace

TaskKind toyKind() {
  return {"toy", "the toy task of Section IV-A (clockwise or counter-clockwise GUEs)", {}, loadToy, toyStream};
}

}  // namespace uabs::tasks
