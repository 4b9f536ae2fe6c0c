#pragma once
/// \file journal.hpp
/// The service's journal of tasks: `<state>/journal.jsonl`, an append-only JSON Lines
/// file of state transitions, each line fsync'ed before the service acts on it, replayed
/// on start. Events (field "event"):
///   service   a service process started or stopped (pid, reason)
///   queued    task `seq` entered the queue (source spool|generator, name, file, kind)
///   started   attempt `attempt` ("<seq>.<n>") of task `seq` began as stream task `index`
///   aborted   that attempt ended without a result (signal, crash found on restart, retry)
///   done      that attempt completed: its lines in the logs are the task's result
///   failed    the task will not be run again (reason: file, field, message)
/// A task is queued -> running -> done | failed; an aborted attempt puts it back to
/// queued. Log lines carry the attempt id; a reader keeps only the lines whose attempt is
/// the one the journal says completed (docs/logs.md).

#include <filesystem>
#include <map>
#include <string>

#include "uabs/core/config_fields.hpp"
#include "uabs/core/files.hpp"

namespace uabs::service {

enum class TaskStatus { Queued, Running, Done, Failed };
const char* statusName(TaskStatus s) noexcept;

struct TaskRecord {
  int seq = 0;                   ///< arrival number, 0, 1, 2, ... over the life of the state folder
  std::string source;            ///< "spool" or "generator"
  std::string name;              ///< the file name as dropped (spool), or "generator-<g>"
  std::string file;              ///< where the task file sits while the task is pending
  std::string kind;              ///< task kind (tasks/task_kinds.hpp)
  int generator_index = -1;      ///< g for generator tasks
  TaskStatus status = TaskStatus::Queued;
  int attempts = 0;              ///< attempts started
  int simulation_failures = 0;   ///< attempts aborted because the simulation failed
  int crashes = 0;               ///< attempts that ended with the process (found running on restart)
  std::string attempt;           ///< id of the last attempt started
  std::string completed_attempt; ///< id of the attempt whose results count (done)
  int index = -1;                ///< stream position i (tasks done before it) of the completed attempt
  config::Json failure;          ///< reason (failed)
  config::Json result;           ///< summary of the completed attempt (mean packets, ...)
  config::Json note;             ///< extra fields of the queued line (e.g. name_utf8, original_name)
};

/// "2024-05-01T12:00:00.123Z"
std::string utcNow();

/// Reads a journal without opening it for writing (inspect). Unparsable lines are skipped.
std::map<int, TaskRecord> replayJournal(const std::filesystem::path& file);

class Journal {
 public:
  /// Opens (creates) and replays `file`.
  explicit Journal(const std::filesystem::path& file);

  const std::map<int, TaskRecord>& tasks() const noexcept { return tasks_; }
  const TaskRecord* find(int seq) const;
  int nextSeq() const noexcept { return next_seq_; }
  int doneCount() const noexcept;
  int failedCount() const noexcept;
  /// Generator tasks queued so far (the next generator index).
  int generatorCount() const noexcept { return generator_count_; }

  /// Appends `queued` (r.seq must be new; r.status is set to queued).
  void queued(TaskRecord r);
  /// Appends `started`; returns the new attempt id.
  std::string started(int seq, int index);
  /// `cause` "simulation" counts towards the retry limit, "crash" towards the crash limit
  /// (crash_guard.hpp); "signal" towards none.
  void aborted(int seq, const std::string& reason, const std::string& cause);
  void done(int seq, const std::string& attempt, int index, const config::Json& result);
  void failed(int seq, const config::Json& reason);
  /// Any other line (service start/stop).
  void note(config::Json line);

  /// Makes `seq` known to the sequence counter (recovered files).
  void reserveSeq(int seq) { next_seq_ = std::max(next_seq_, seq + 1); }

 private:
  void apply(const config::Json& line);
  void append(config::Json line);

  std::filesystem::path file_;
  JsonlWriter out_;
  std::map<int, TaskRecord> tasks_;
  int next_seq_ = 0;
  int generator_count_ = 0;
};

}  // namespace uabs::service
