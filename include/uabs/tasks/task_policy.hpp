#pragma once
/// \file task_policy.hpp
/// What a spool task file may not set. A task file is data from whoever can write to the
/// spool, not configuration of the machine: settings that name programs, output
/// locations and free SUMO arguments come only from the operator's configuration (the
/// `serve` configuration file and `--set`). docs/service.md, "Security model".

#include <string>
#include <vector>

#include "uabs/core/config_fields.hpp"

namespace uabs::tasks {

/// The keys (paths in a SUMO task JSON) only the operator may set.
const std::vector<std::string>& operatorOnlyTaskKeys();

/// Throws ConfigError(file, key, "only the operator's configuration may set this ...")
/// for the first operator-only key present in a task JSON (walked raw, before parsing).
void rejectOperatorOnlyFields(const config::Json& body, const std::string& file);

}  // namespace uabs::tasks
