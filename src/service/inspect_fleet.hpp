#pragma once
// Internal to `uabs inspect` (inspect.hpp): a fleet's per-UABS summary (a `uabs serve`
// state folder or log of fleet.size = U > 1, and `uabs live`'s windows) and the summary
// of a `uabs live` state folder.

#include <filesystem>
#include <ostream>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/service/inspect.hpp"

namespace uabs::service {

/// The current checkpoint of a state folder into summary["checkpoint"] (its error, when
/// it does not read), and that as a text line.
void describeCheckpoint(const std::filesystem::path& state, config::Json& summary);
void formatCheckpoint(const config::Json& summary, std::ostream& out);

/// A fleet's summary from the kept tasks.jsonl lines (each with "uabs": one entry per
/// UABS), or null when they are one UABS's: {"size", "learning" (from the service.json
/// of `state`, when there is one), "uabs": [{"uabs", "mean_packets" (mean over the tasks
/// of its mean packets), "last_packets" (the last task's), "coverage", "served" (means over
/// every episode of the tasks), "start" (its start in the last task)}]}.
config::Json fleetOfTasks(const std::vector<config::Json>& tasks, const std::filesystem::path& state);

/// A `uabs live` state folder (it has live.json): its settings, checkpoint and windows,
/// with the fleet's per-UABS summary when it flies one.
InspectData inspectLive(const std::filesystem::path& state);

/// The "fleet" part of a summary as text (nothing when there is none).
void formatFleet(const config::Json& summary, std::ostream& out);
/// The summary of a live state folder as text.
std::string formatLiveSummary(const InspectData& data);

}  // namespace uabs::service
