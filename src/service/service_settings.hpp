#pragma once
// Internal to `uabs serve`: the settings of a state folder (service.json): resolved from
// the options on the first start, read back and checked against them on every restart.

#include <filesystem>
#include <memory>
#include <string>

#include "uabs/service/serve.hpp"

namespace uabs::service {

/// The format tag of service.json.
inline constexpr const char* kSettingsFormat = "uabs-service-1";

struct Settings {
  runner::ExperimentConfig config;
  std::string method = "comps";
  std::uint64_t seed = 0;
  std::string scenario;
  long long generate = 0;  ///< -1 endless, 0 none, else K

  config::Json json() const {
    return config::Json{{"format", kSettingsFormat}, {"config", runner::resolvedJson(config)}, {"method", method},
                {"seed", seed},              {"scenario", scenario},           {"generate", generate}};
  }
};

/// The settings of this start: the options, else what service.json holds; throws
/// ConfigError naming the first differing key when they disagree with service.json, and
/// naming log.steps when a fleet (fleet.size > 1) is asked for the step log.
Settings resolveSettings(const ServeOptions& o);

/// The service's learner on `store_folder`: the method, or with a fleet (fleet.size > 1) a
/// learn::FleetMethod (its store per UABS in store_folder/uabs_<u>, pooled: fleet/).
std::unique_ptr<learn::Method> makeServiceMethod(const runner::ExperimentConfig& config, const std::string& method,
                                                 std::uint64_t seed, int input_dim,
                                                 const std::filesystem::path& store_folder);
inline std::unique_ptr<learn::Method> makeServiceMethod(const Settings& s, int input_dim,
                                                        const std::filesystem::path& store_folder) {
  return makeServiceMethod(s.config, s.method, s.seed, input_dim, store_folder);
}

}  // namespace uabs::service
