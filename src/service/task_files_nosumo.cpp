// registerSumoTaskKinds() of a build without the SUMO traffic sources: no SUMO kinds.
// (Replaced by task_files_sumo.cpp once the sumo layer is in main.)
#include "uabs/service/task_files.hpp"

namespace uabs::service {

bool registerSumoTaskKinds(TaskKinds&) { return false; }

}  // namespace uabs::service
