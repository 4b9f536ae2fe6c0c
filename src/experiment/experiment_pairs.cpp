#include "uabs/experiment/experiment_pairs.hpp"

#include <charconv>

#include "uabs/core/error.hpp"
#include "uabs/runner/experiment_config.hpp"

namespace uabs::experiment {

using namespace uabs::runner;  // the runner layer (one namespace down)

namespace fs = std::filesystem;
using config::Json;

namespace {

bool parseInt(const std::string& text, int& value) {
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, value);
  return r.ec == std::errc() && r.ptr == end && !text.empty();
}

}  // namespace

PairFilter parseShard(const std::string& text) {
  const auto slash = text.find('/');
  PairFilter f;
  if (slash == std::string::npos || !parseInt(text.substr(0, slash), f.shard) ||
      !parseInt(text.substr(slash + 1), f.shards) || f.shards < 1 || f.shard < 0 || f.shard >= f.shards)
    throw Error("--shard " + text + ": expected I/N with 0 <= I < N, e.g. 0/4");
  return f;
}

std::vector<ExperimentPair> experimentPairs(const ExperimentConfig& config) {
  std::vector<ExperimentPair> out;
  const int seeds = static_cast<int>(config.experiment.seeds.size());
  for (std::size_t m = 0; m < config.experiment.methods.size(); ++m)
    for (std::size_t s = 0; s < config.experiment.seeds.size(); ++s)
      out.push_back({static_cast<int>(m) * seeds + static_cast<int>(s), config.experiment.methods[m],
                     config.experiment.seeds[s]});
  return out;
}

Json missingPairs(const fs::path& out) {
  const Json config = config::loadJsonFile((out / "config.json").string());
  const Json& methods = config.at("experiment").at("methods");
  const Json& seeds = config.at("experiment").at("seeds");
  Json missing = Json::array();
  int index = 0;
  for (const auto& m : methods) {
    for (const auto& s : seeds) {
      const std::string method = m.get<std::string>();
      const std::uint64_t seed = s.get<std::uint64_t>();
      if (!fs::exists(out / method / ("seed_" + std::to_string(seed)) / "done.json"))
        missing.push_back(Json{{"pair", index}, {"method", method}, {"seed", seed}});
      ++index;
    }
  }
  return missing;
}

std::string pairLabel(const Json& pair) {
  return pair.at("method").get<std::string>() + " s" + std::to_string(pair.at("seed").get<std::uint64_t>()) + " (pair " +
         std::to_string(pair.at("pair").get<int>()) + ")";
}

}  // namespace uabs::experiment
