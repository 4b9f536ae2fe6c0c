// Notes for a task's failure reason: the net-version check of SUMO tasks.

#include "uabs/tasks/task_notes.hpp"

#include <spdlog/spdlog.h>

#include "uabs/core/files.hpp"
#include "uabs/core/utf8.hpp"
#include "uabs/traffic/net_version.hpp"

namespace uabs::tasks {

namespace fs = std::filesystem;
using config::Json;

void noteNetVersion(const std::string& task_name, const traffic::SumoConfig& sumo, const fs::path& work) {
  const auto warning = traffic::newerNetWarning(sumo);
  if (!warning) return;
  spdlog::warn("serve: {}: {}", task_name, *warning);
  try {
    makeDirectories(work);
    writeFileAtomic(work / "notes.json", safeDump(Json{{"hint", *warning}}, 2) + "\n");
  } catch (const std::exception&) {
  }
}


void addTaskNotes(Json& reason, const fs::path& work) {
  std::error_code ec;
  const fs::path f = work / "notes.json";
  if (!fs::is_regular_file(f, ec)) return;
  try {
    const Json notes = config::loadJsonFile(f.string());
    if (notes.contains("hint") && notes["hint"].is_string()) {
      reason["hint"] = notes["hint"];
      if (reason.contains("message") && reason["message"].is_string())
        reason["message"] = reason["message"].get<std::string>() + " (" + notes["hint"].get<std::string>() + ")";
    }
  } catch (const std::exception&) {
  }
}
}  // namespace uabs::tasks
