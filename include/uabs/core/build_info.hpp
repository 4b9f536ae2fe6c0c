#pragma once
/// \file build_info.hpp
/// What built this binary and what it runs on, recorded next to every run's results.

#include <nlohmann/json.hpp>

namespace uabs {

/// {"version", "git", "compiler", "build_type", "arch_flags"}.
nlohmann::ordered_json buildInfo();

/// {"hostname", "cpu", "cores", "memory_gib", "os"} of this machine.
nlohmann::ordered_json machineInfo();

/// Local time as ISO 8601 ("2026-12-12T10:45:42+0000").
std::string nowIso8601();

}  // namespace uabs
