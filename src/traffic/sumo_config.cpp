#include "uabs/traffic/sumo_config.hpp"

#include "uabs/core/rng.hpp"

namespace uabs::traffic {

namespace {
void absolute(std::string& file, const std::filesystem::path& base) {
  if (file.empty()) return;
  const std::filesystem::path p(file);
  if (p.is_relative()) file = (base / p).lexically_normal().string();
}
}  // namespace

void resolvePaths(SumoConfig& config, const std::filesystem::path& base) {
  absolute(config.sumocfg, base);
  absolute(config.net_file, base);
  absolute(config.osm_file, base);
  for (auto& f : config.route_files) absolute(f, base);
  for (auto& f : config.additional_files) absolute(f, base);
  absolute(config.output_dir, base);
  absolute(config.gui.screenshot_dir, base);
  absolute(config.gui.settings_file, base);
  // `binary` is a command name unless it contains a slash.
  if (config.binary.find('/') != std::string::npos) absolute(config.binary, base);
}

const std::string& scenarioFile(const SumoConfig& c) noexcept {
  return !c.sumocfg.empty() ? c.sumocfg : (!c.net_file.empty() ? c.net_file : c.osm_file);
}

std::uint32_t sumoSeedFor(SumoSeedPolicy policy, std::uint32_t sumo_seed, std::uint64_t episode_seed) noexcept {
  constexpr std::uint64_t kRange = 2147483647ULL;  // SUMO's --seed is an int; keep it in [0, 2^31 - 2]
  if (policy == SumoSeedPolicy::Fixed) return static_cast<std::uint32_t>(sumo_seed % kRange);
  if (policy == SumoSeedPolicy::Given) return static_cast<std::uint32_t>(episode_seed % kRange);
  return static_cast<std::uint32_t>(deriveSeed(sumo_seed, episode_seed) % kRange);
}

}  // namespace uabs::traffic
