#pragma once
/// \file net_version.hpp
/// The `version` attribute of a SUMO net (`<net version="1.20" ...>`) against the SUMO
/// this build runs: a net written by a newer SUMO may fail, or make the embedded SUMO
/// abort, in an older one. The fix is to rewrite it with the installed netconvert.

#include <optional>
#include <string>

#include "uabs/traffic/sumo_config.hpp"

namespace uabs::traffic {

/// "1.15.0": the SUMO (libsumo) this build links.
std::string installedSumoVersion();

/// The `version` attribute of the net's root element (plain or gzipped), or nullopt if
/// the file cannot be read or has none.
std::optional<std::string> netFileVersion(const std::string& net_file);

/// The net a configuration runs: net_file, else the sumocfg's net-file (absolute).
std::optional<std::string> configuredNet(const SumoConfig& config);

/// A warning (what, and the fix `netconvert -s NET -o NET2`) when the configuration's net
/// was written by a newer SUMO than the installed one; nullopt when it was not (or when
/// the net cannot be read: SUMO reports that itself).
std::optional<std::string> newerNetWarning(const SumoConfig& config);

}  // namespace uabs::traffic
