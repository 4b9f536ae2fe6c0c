#pragma once
/// \file checkpoint.hpp
/// What the service keeps between tasks, replaced atomically as a whole.
///
///   <state>/checkpoint.json            the manifest: which version is current
///   <state>/checkpoints/<version>/     one version, never changed once named
///       checkpoint.json                version, tasks done, last task and attempt, files
///       method/                        Method::saveState (theta0.vec, theta_previous.vec)
///       init.vec                       the initialisation the next task starts from
///       store/task_<i>.exp             CoMPS's experience store (hard links)
///   <state>/store/                     the working experience store the method writes
///
/// Writing version v: build `checkpoints/<v>.tmp/`, fsync every file and folder, rename
/// it to `checkpoints/<v>/`, then replace the manifest atomically (writeFileAtomic): that
/// rename is the commit point. Store files are immutable once written (the store replaces
/// a file by rename), so a checkpoint holds them as hard links, at no copying cost.
/// Loading restores `<state>/store/` to exactly the checkpoint's files (what a crashed
/// task added is dropped) before the method is built on it. Older versions and leftover
/// `.tmp` folders are removed after the manifest has moved on.

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>

#include "uabs/core/config_fields.hpp"
#include "uabs/learn/method.hpp"

namespace uabs::service {

struct CheckpointInfo {
  int version = 0;
  int tasks_done = 0;         ///< stream tasks completed (the next task's index i)
  int last_seq = -1;          ///< journal seq of the last task included
  std::string last_attempt;   ///< its completed attempt id
  std::string method;
  std::string time;
  std::filesystem::path folder;  ///< absolute folder of this version
  int store_files = 0;
};

/// The current checkpoint of a state folder, if any (reads the manifest and the
/// version's own checkpoint.json; throws IoError/ConfigError naming the file when they
/// are unreadable or a listed file is missing).
std::optional<CheckpointInfo> currentCheckpoint(const std::filesystem::path& state);

/// Writes version `info.version` from the method and the working store, then makes it
/// current. `info.folder` is filled in.
void writeCheckpoint(const std::filesystem::path& state, const learn::Method& method, CheckpointInfo& info);

/// The commit point of a learned task (`uabs serve`: a spool or generator task; `uabs
/// live`: a window): writes version `version` with `tasks_done`, the task's journal seq
/// (live: the window) and attempt id, makes it current and removes the older versions.
CheckpointInfo commitCheckpoint(const std::filesystem::path& state, const learn::Method& method, int version,
                                int tasks_done, int last_seq, const std::string& last_attempt);

/// Makes `<state>/store/` hold exactly the files of `info`'s store (no checkpoint: empty).
void restoreStore(const std::filesystem::path& state, const std::optional<CheckpointInfo>& info);

/// Loads the method state of `info` (Method::loadState of its method/ folder).
void loadCheckpoint(const CheckpointInfo& info, learn::Method& method);

/// Reads every file of a checkpoint (vectors, experience headers): true, or an exception
/// naming the bad file. For `uabs inspect --check` and tests.
void verifyCheckpoint(const CheckpointInfo& info);

/// The initialisation saved with a checkpoint (init.vec), if the method had one.
std::optional<Eigen::VectorXd> checkpointInitialisation(const CheckpointInfo& info);

/// Removes every version but the current one (and leftover .tmp folders).
void pruneCheckpoints(const std::filesystem::path& state, int keep_version);

}  // namespace uabs::service
