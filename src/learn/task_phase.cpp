// The task-phase registry: the list in task_phases.def, looked up by name.

#include "uabs/learn/task_phase.hpp"

#include "uabs/core/error.hpp"
#include "uabs/core/registry.hpp"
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

std::string taskPhaseNames() { return namesOf(taskPhaseRegistry()); }

bool isTaskPhase(const std::string& name) { return findByName(taskPhaseRegistry(), name) != nullptr; }

std::unique_ptr<TaskPhase> makeTaskPhase(const policy::MlpPolicy& policy, const ReinforceConfig& config) {
  if (const TaskPhaseInfo* p = findByName(taskPhaseRegistry(), config.task_phase)) return p->make(policy, config);
  throw ConfigError("", "reinforce.task_phase",
                    "unknown task-phase learner \"" + config.task_phase + "\" (one of: " + taskPhaseNames() + ")");
}

}  // namespace uabs::learn
