#pragma once
/// \file scenario.hpp
/// Where a run's task stream comes from: `scenario.kind` names a task kind of the
/// registry (task_kinds.hpp) that makes streams ("toy": the two alternating tasks of
/// Section IV-A; "sumo": the urban tasks of Section IV-B on a SUMO scenario), with the
/// settings of those kinds.

#include <optional>
#include <string>

#include "uabs/core/config_fields.hpp"
#include "uabs/env/toy.hpp"
#include "uabs/traffic/sumo_config.hpp"

namespace uabs::tasks {

/// A SUMO task stream with the experiments' default: record each task's traffic once
/// and replay it for every (seed, method) pair.
struct ExperimentSumoStream : traffic::SumoTaskStreamConfig {
  ExperimentSumoStream() { traffic.mode = traffic::TrafficMode::Replay; }
};

/// Empty when `kind` names a registered task kind that makes streams, else the problem.
std::string scenarioKindProblem(const std::string& kind);

struct ScenarioConfig {
  std::string kind = "toy";
  env::ToyConfig toy;
  std::optional<ExperimentSumoStream> sumo;  ///< kind = sumo

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("kind", kind, any(),
      "task kind of the stream: toy (the two alternating tasks of Section IV-A), sumo (the urban tasks of Section "
      "IV-B on a SUMO scenario)");
    v("toy", toy, any(), "toy scenario (kind = toy)");
    v("sumo", sumo, any(),
      "SUMO task stream (kind = sumo); its k is experiment.tasks, relative paths are relative to the configuration file");
  }
  template <class R>
  void validate(const R& r) const {
    if (const std::string p = scenarioKindProblem(kind); !p.empty()) r.failField("kind", p);
    if (kind == "sumo" && !sumo) r.failField("sumo", "required when kind is \"sumo\"");
  }
};

}  // namespace uabs::tasks
