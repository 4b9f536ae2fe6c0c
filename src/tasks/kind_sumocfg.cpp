// Task kind "sumocfg": a .sumocfg dropped into the spool as is becomes one task of the
// urban distribution on it.

#include "sumo_task.hpp"
#include "uabs/tasks/task_notes.hpp"

namespace uabs::tasks {

namespace {

TaskInstance loadSumocfg(const TaskFileContext& c, const config::Json*) {
  traffic::SumoTaskStreamConfig stream = sumoFileStreamBase(c.scenario);
  stream.traffic.sumo.sumocfg = c.file.string();
  noteNetVersion(c.name, stream.traffic.sumo, c.work);
  stream.seed = sumoFileTaskSeed(c);
  return sumoFileTask(c, stream, config::Json(), "", c.name);
}

}  // namespace

TaskKind sumocfgKind() {
  return {"sumocfg", "a .sumocfg: one task of the urban distribution on it", {".sumocfg"}, loadSumocfg, {}};
}

}  // namespace uabs::tasks
