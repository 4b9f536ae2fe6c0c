#pragma once
/// \file crash_guard.hpp
/// Tasks that kill the service process (a SUMO abort, a segfault, the OOM killer) must
/// not loop forever: on restart the journal shows their attempt as running with no end
/// (recorded as aborted with cause "crash"); a task with `retries` + 1 such attempts goes
/// to failed/ with cause "crash", and the queue moves on. Also a test-only way to make a
/// task abort the process. (The notes a loader leaves for a failure reason:
/// tasks/task_notes.hpp.)

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/service/journal.hpp"
#include "uabs/traffic/sumo_config.hpp"

namespace uabs::service {

/// While it lives, the service's log lines also go to <state>/logs/service.log (rotated
/// at 4 MB, two old files kept), flushed line by line, so that the lines before a crash
/// survive it and failCrashLoops can quote them.
class ServiceLog {
 public:
  explicit ServiceLog(const std::filesystem::path& state);
  ~ServiceLog();
  ServiceLog(const ServiceLog&) = delete;
  ServiceLog& operator=(const ServiceLog&) = delete;
  /// The last `lines` lines written before this process opened the log (the previous run's end).
  std::vector<std::string> previousRunTail(int lines) const;

 private:
  std::filesystem::path file_;
  std::uintmax_t start_ = 0;
  std::shared_ptr<void> sink_;
};

/// Fails every queued task of `journal` whose crashed attempts reached `retries` + 1:
/// writes failed/<seq>-<name>.reason.json (cause "crash", attempts, crashes, the last
/// lines of its logs in work/<seq>/), moves its file from the spool to failed/ and
/// journals it. Returns how many it failed.
int failCrashLoops(Journal& journal, const std::filesystem::path& state, const std::filesystem::path& spool,
                   int retries, const ServiceLog* log = nullptr);

/// The last `lines` lines of the most recent *.log files under `folder` (SUMO's error
/// and server logs), newest first: {"file": ..., "lines": [...]}.
config::Json logTails(const std::filesystem::path& folder, int lines = 20);

/// Test-only: aborts the process when the environment variable UABS_TEST_ABORT_TASK
/// equals `task_name` (a task that crashes the service, for the crash-loop test).
void abortIfTestCrashTask(const std::string& task_name);

}  // namespace uabs::service
