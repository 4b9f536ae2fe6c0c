#pragma once
/// \file fleet_references.hpp
/// The reference policies of actors.hpp in fleet form (placeholder: hover only, until the
/// fleet references land).

#include <memory>
#include <string>

#include "uabs/env/fleet_episode.hpp"

namespace uabs::learn {

bool isFleetReference(const std::string& name);
std::unique_ptr<env::FleetActor> makeFleetReference(const std::string& name);

}  // namespace uabs::learn
