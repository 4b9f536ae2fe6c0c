#include "uabs/service/method_factory.hpp"

namespace uabs::service {

learn::MethodSetup methodSetup(const ExperimentConfig& config, learn::MethodKind kind, std::uint64_t seed,
                               int input_dim, const std::filesystem::path& store_folder) {
  learn::MethodSetup setup;
  setup.kind = kind;
  setup.input_dim = input_dim;
  setup.policy = config.policy;
  setup.reinforce = config.reinforce;
  setup.comps = config.comps;
  setup.seed = seed;
  setup.store_folder = store_folder;
  return setup;
}

}  // namespace uabs::service
