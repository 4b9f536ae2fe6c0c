#pragma once
/// \file inspect.hpp
/// `uabs inspect STATE_OR_LOG`: a readable summary of a service state folder (or of a
/// tasks.jsonl / episodes.jsonl, or a folder holding them): tasks done / failed / queued,
/// failure reasons, packets per task, and the trend of the adaptation speed; CSV export.
/// A fleet's (fleet.size > 1) adds per UABS its packets, coverage, served and start. A
/// `uabs live` state folder (it has live.json): its methods, checkpoint and windows (and a
/// fleet's per-UABS columns with their last end positions).
///
/// Lines of aborted attempts are dropped: with a journal, a line counts only if its
/// "attempt" is the attempt the journal records as completed for that task; without
/// one, only the last attempt of each task that wrote a tasks.jsonl line counts (a task
/// line is written only by an attempt that finished its episodes).

#include <filesystem>
#include <string>

#include "uabs/core/config_fields.hpp"

namespace uabs::service {

struct InspectData {
  config::Json summary;               ///< everything below, as JSON (inspect --json)
  std::vector<config::Json> tasks;    ///< kept tasks.jsonl lines, in stream order
  std::vector<config::Json> episodes; ///< kept episodes.jsonl lines
  int dropped_task_lines = 0;
  int dropped_episode_lines = 0;
  int unparsable_lines = 0;
};

/// Reads a state folder, a log folder or a log file. Throws IoError when nothing is there.
InspectData inspect(const std::filesystem::path& path);

/// The summary as text.
std::string formatSummary(const InspectData& data);

/// CSV: one row per kept task / per kept episode.
void writeTasksCsv(const InspectData& data, const std::filesystem::path& file);
void writeEpisodesCsv(const InspectData& data, const std::filesystem::path& file);

/// Least-squares slope of y over x = 0, 1, ... (0 for fewer than two points).
double slope(const std::vector<double>& y);

}  // namespace uabs::service
