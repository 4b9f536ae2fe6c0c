// Task kind "osm": an OpenStreetMap extract dropped into the spool; netconvert makes a net
// in the task's work folder and the urban task generator makes the demand.

#include "sumo_task.hpp"
#include "uabs/core/error.hpp"

namespace uabs::tasks {

namespace {

TaskInstance loadOsm(const TaskFileContext& c, const config::Json*) {
  const std::filesystem::path net = c.work / "net.net.xml.gz";
  try {
    traffic::convertOsm(c.file.string(), net.string(), 600.0);
  } catch (const SimulationError& e) {
    throw ConfigError(c.name, "", std::string("netconvert rejected this OpenStreetMap file: ") + e.what());
  }
  traffic::SumoTaskStreamConfig stream = sumoFileStreamBase(c.scenario);
  stream.traffic.sumo.net_file = net.string();
  stream.seed = sumoFileTaskSeed(c);
  TaskInstance t = sumoFileTask(c, stream, config::Json(), "", c.name);
  t.details["net"] = net.string();
  return t;
}

}  // namespace

TaskKind osmKind() {
  return {"osm", "an OpenStreetMap extract: netconvert makes the net, the task generator the demand",
          {".osm", ".osm.xml", ".osm.xml.gz", ".osm.gz"}, loadOsm, {}};
}

}  // namespace uabs::tasks
