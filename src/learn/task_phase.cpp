// The task-phase registry: the list in task_phases.def, looked up by name.

#include "uabs/learn/task_phase.hpp"

#include "uabs/core/error.hpp"
#include "uabs/learn/reinforce.hpp"

namespace uabs::learn {

#define UABS_TASK_PHASE(f) TaskPhaseInfo f();
#include "task_phases.def"
#undef UABS_TASK_PHASE

const std::vector<TaskPhaseInfo>& taskPhaseRegistry() {
  static const std::vector<TaskPhaseInfo> all{
#define UABS_TASK_PHASE(f) f(),
#include "task_phases.def"
#undef UABS_TASK_PHASE
  };
  return all;
}

std::string taskPhaseNames() {
  std::string s;
  for (const auto& p : taskPhaseRegistry()) s += (s.empty() ? "" : ", ") + p.name;
  return s;
}

bool isTaskPhase(const std::string& name) {
  for (const auto& p : taskPhaseRegistry())
    if (p.name == name) return true;
  return false;
}

std::unique_ptr<TaskPhase> makeTaskPhase(const policy::MlpPolicy& policy, const ReinforceConfig& config) {
  for (const auto& p : taskPhaseRegistry())
    if (p.name == config.task_phase) return p.make(policy, config);
  throw ConfigError("", "reinforce.task_phase",
                    "unknown task-phase learner \"" + config.task_phase + "\" (one of: " + taskPhaseNames() + ")");
}

}  // namespace uabs::learn
