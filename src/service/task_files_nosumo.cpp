// registerSumoTaskKinds() of a build without the SUMO traffic sources: no SUMO kinds.
// (Replaced by task_files_sumo.cpp once the sumo layer is in main.)
#include "uabs/core/error.hpp"
#include "uabs/service/task_files.hpp"

namespace uabs::service {

bool registerSumoTaskKinds(TaskKinds&) { return false; }

std::unique_ptr<env::StepObserver> makeLiveViewObserver(const env::UabsEnv&) { return nullptr; }

std::unique_ptr<env::TaskStream> makeScenarioGenerator(const ExperimentConfig&, const std::string& scenario, long long,
                                                       std::uint64_t, const std::filesystem::path&, bool, double) {
  throw ConfigError("--scenario", "", "a scenario generator (" + scenario +
                                          ") needs the SUMO task kinds, which this build lacks");
}

}  // namespace uabs::service
