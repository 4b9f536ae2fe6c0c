#pragma once
// Internal to the SUMO task kinds: the one conversion of a SUMO task (traffic::SumoTask,
// as the urban task generator makes it) into a TaskInstance, and what the file kinds
// (sumo JSON, .sumocfg, OSM) share.

#include <array>
#include <memory>

#include "uabs/tasks/task_kinds.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

namespace uabs::tasks {

/// The paper's operating area: 1500 m x 900 m of the city (Section IV-B).
inline constexpr std::array<double, 2> kPaperArea{1500.0, 900.0};

struct SumoTaskOptions {
  bool keep_start = false;  ///< p_u[0] of `params` wins over the generated one (a task file set it)
  bool keep_p_msg = false;  ///< p_msg of `params` wins
  bool gui = false;         ///< run in sumo-gui
  double realtime = 0.0;    ///< with gui: pacing (0 = 1x)
};

/// Task `st` over `params`: the task's area, p_u[0] and p_msg (unless kept), its traffic
/// with the step length of `params`. The task decides the SUMO seed of every episode
/// (TaskInstance::trafficSeed: sumo_seed, or one derived per episode) and hands it over.
TaskInstance sumoTaskInstance(const traffic::SumoTask& st, env::TaskParams params, const SumoTaskOptions& options);

/// One task of the urban distribution from a one-task stream configuration over the
/// service's task parameters and a task file's "task" overrides (the file kinds).
TaskInstance sumoFileTask(const TaskFileContext& c, traffic::SumoTaskStreamConfig stream, const config::Json& overrides,
                          const std::string& id, const std::string& scenario_label);

/// What a SUMO file task starts from: the service's SUMO settings and task distribution
/// (scenario.sumo: warm-up, mode, trace folder, seeds, backend, demand, area size), less
/// what belongs to a scenario (its files, area, added demand, name); SUMO's defaults
/// when the service has no SUMO scenario.
traffic::SumoTaskStreamConfig sumoFileStreamBase(const ScenarioConfig* service);

/// A spool task's seed (synthetic demand, UABS start) from its arrival number.
std::uint64_t sumoFileTaskSeed(const TaskFileContext& c);

/// True for SUMO nets (.net.xml, .net.xml.gz).
bool isNetFile(const std::string& file);

}  // namespace uabs::tasks
