#pragma once
/// \file method_factory.hpp
/// Building a method from an ExperimentConfig (used by experiments and the service).

#include <filesystem>
#include <memory>

#include "uabs/learn/method.hpp"
#include "uabs/service/experiment_config.hpp"

namespace uabs::service {

learn::MethodSetup methodSetup(const ExperimentConfig& config, learn::MethodKind kind, std::uint64_t seed,
                               int input_dim, const std::filesystem::path& store_folder);

}  // namespace uabs::service
