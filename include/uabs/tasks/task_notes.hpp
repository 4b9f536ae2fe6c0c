#pragma once
/// \file task_notes.hpp
/// Notes a task's loader leaves in the task's work folder for its failure reason: e.g. a
/// net written by a newer SUMO than the installed one (the reason then names the fix).

#include <filesystem>
#include <string>

#include "uabs/core/config_fields.hpp"
#include "uabs/traffic/sumo_config.hpp"

namespace uabs::tasks {

/// Checks the net of a SUMO task before it runs: a net written by a newer SUMO than the
/// installed one is logged as a warning and noted in `work`/notes.json, so that a failure
/// of the task says so with the fix (addTaskNotes).
void noteNetVersion(const std::string& task_name, const traffic::SumoConfig& sumo, const std::filesystem::path& work);

/// Adds what a task's loader noted (`work`/notes.json: "hint") to its failure reason.
void addTaskNotes(config::Json& reason, const std::filesystem::path& work);

}  // namespace uabs::tasks
