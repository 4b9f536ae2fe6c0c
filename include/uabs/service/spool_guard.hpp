#pragma once
/// \file spool_guard.hpp
/// Defences of the spool against what users (or attackers) drop into it: names that are
/// not UTF-8 or too long for the derived names, entries that are not regular files
/// (symbolic links are never followed), files still settling when --exit-when-idle
/// would exit, and temporary files left by a killed service.

#include <filesystem>
#include <string>

#include "uabs/core/config_fields.hpp"

namespace uabs::service {

/// Longest stored name (bytes): "<seq>-<name>.reason.json.tmp.<pid>" and
/// ".uabs-taken-<seq>-<name>" must fit NAME_MAX (255).
constexpr std::size_t kMaxStoredName = 200;

/// The name a spool file is kept under: valid UTF-8 (invalid bytes replaced by U+FFFD)
/// and at most kMaxStoredName bytes (shortened deterministically: its start, a hash of
/// the whole name and its ending, so the kind's suffix stays). `note` gets what was
/// changed ({"name_utf8": false, "original_name": "<escaped>", "name_shortened": true}).
std::string storedSpoolName(const std::string& name, config::Json* note = nullptr);

/// `name` with bytes that are not printable UTF-8 written as \xHH (for logs).
std::string escapedName(const std::string& name);

/// Throws ConfigError(name, "", why) unless `file` is a regular file (lstat: a symbolic
/// link is reported as one, never followed).
void requireRegularTaskFile(const std::filesystem::path& file, const std::string& name);

/// True if the entry itself exists (lstat: a dangling symbolic link exists).
bool entryExists(const std::filesystem::path& path);

/// Removes temporary files a killed service left behind (`*.tmp.<pid>` of atomic
/// writes whose process is gone, and `*.tmp` of cross-device moves) in the state
/// folder, failed/ and tasks/. Call with the state lock held. Returns how many.
int removeStaleTemporaries(const std::filesystem::path& state);

}  // namespace uabs::service
