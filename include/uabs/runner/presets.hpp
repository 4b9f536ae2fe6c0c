#pragma once
/// \file presets.hpp
/// Named configurations shipped with uabs (`uabs preset NAME` prints one):
///   toy            Section IV-A, Table I toy column, toy radio values of docs/model.md
///   urban          Section IV-B, Table I urban column, on sumo_scenarios/default
///   urban-bologna  the same on ../shared/scenarios/bologna/joined (when present)
///   urban-conflicting  urban with conflicting tasks: all ground users on one corridor,
///                  A -> B on even tasks, B -> A on odd ones (docs/model.md)
/// Every value not named in a preset is the default of its config struct.

#include <string>
#include <vector>

#include "uabs/core/config_fields.hpp"

namespace uabs::runner {

/// The names of the presets.
std::vector<std::string> presetNames();
/// True if `name` is a preset.
bool isPreset(const std::string& name);
/// The preset as JSON (a partial configuration).
config::Json presetJson(const std::string& name);

/// What `uabs preset NAME` prints: the preset's configuration with every key, except the
/// constants the radio environment derives (task.radio.los_a, los_b, eta_los_db,
/// eta_nlos_db), which stay null ("from the environment") unless the preset sets them:
/// so a copy whose "environment" is edited gets that environment's constants.
config::Json presetFileJson(const std::string& name);

}  // namespace uabs::runner
