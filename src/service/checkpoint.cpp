#include "uabs/service/checkpoint.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <set>
#include <vector>

#include "uabs/core/binary_io.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/learn/experience_store.hpp"
#include "uabs/service/journal.hpp"

namespace uabs::service {

namespace fs = std::filesystem;
using config::Json;

namespace {

constexpr const char* kFormat = "uabs-checkpoint-1";

std::string versionName(int v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", v);
  return buf;
}

void syncTree(const fs::path& folder) {
  for (const auto& e : fs::recursive_directory_iterator(folder)) syncPath(e.path());
  syncPath(folder);
}

bool isStoreFile(const fs::path& p) {
  const std::string n = p.filename().string();
  return n.rfind("task_", 0) == 0 && n.size() > 4 && n.substr(n.size() - 4) == ".exp";
}

/// The experience-store files under `root`, relative to it (a fleet's stores are subfolders).
std::vector<fs::path> storeFiles(const fs::path& root) {
  std::vector<fs::path> out;
  if (!fs::exists(root)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file() && isStoreFile(e.path())) out.push_back(fs::relative(e.path(), root));
  std::sort(out.begin(), out.end());
  return out;
}

bool sameFile(const fs::path& a, const fs::path& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_ino == sb.st_ino && sa.st_dev == sb.st_dev;
}

void linkOrCopy(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_hard_link(from, to, ec);
  if (ec) {
    fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
    if (ec) throw IoError(to.string() + ": cannot link or copy " + from.string() + ": " + ec.message());
  }
}

}  // namespace

std::optional<CheckpointInfo> currentCheckpoint(const fs::path& state) {
  const fs::path manifest = state / "checkpoint.json";
  if (!fs::exists(manifest)) return std::nullopt;
  const Json m = config::loadJsonFile(manifest.string());
  if (m.value("format", "") != kFormat) throw ConfigError(manifest.string(), "format", "not a uabs checkpoint manifest");
  const fs::path folder = state / m.value("folder", "");
  const fs::path own = folder / "checkpoint.json";
  const Json j = config::loadJsonFile(own.string());
  CheckpointInfo info;
  info.version = j.value("version", -1);
  if (info.version != m.value("version", -2))
    throw ConfigError(own.string(), "version", "does not match the manifest " + manifest.string());
  info.tasks_done = j.value("tasks_done", 0);
  info.last_seq = j.value("last_seq", -1);
  info.last_attempt = j.value("last_attempt", "");
  info.method = j.value("method", "");
  info.time = j.value("time", "");
  info.folder = fs::absolute(folder);
  for (const auto& f : j.value("files", Json::array())) {
    const fs::path p = folder / f.get<std::string>();
    if (!fs::exists(p)) throw IoError(p.string() + ": listed in " + own.string() + " but missing");
    if (isStoreFile(p)) ++info.store_files;
  }
  return info;
}

void writeCheckpoint(const fs::path& state, const learn::Method& method, CheckpointInfo& info) {
  const fs::path root = state / "checkpoints";
  makeDirectories(root);
  const fs::path final_folder = root / versionName(info.version);
  const fs::path tmp = root / (versionName(info.version) + ".tmp");
  std::error_code ec;
  fs::remove_all(tmp, ec);
  if (fs::exists(final_folder)) fs::remove_all(final_folder, ec);  // an uncommitted earlier try
  makeDirectories(tmp / "method");
  makeDirectories(tmp / "store");
  method.saveState(tmp / "method");
  if (const auto init = method.nextInitialisation()) writeVectorFile(tmp / "init.vec", *init);
  for (const auto& rel : storeFiles(state / "store")) {  // a fleet's stores are subfolders (uabs_<u>/)
    makeDirectories((tmp / "store" / rel).parent_path());
    linkOrCopy(state / "store" / rel, tmp / "store" / rel);
  }
  Json files = Json::array();
  for (const auto& e : fs::recursive_directory_iterator(tmp))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), tmp).generic_string());
  info.method = method.name();
  info.time = utcNow();
  Json j{{"format", kFormat},           {"version", info.version},   {"tasks_done", info.tasks_done},
         {"last_seq", info.last_seq},   {"last_attempt", info.last_attempt}, {"method", info.method},
         {"time", info.time},           {"files", files}};
  writeFileAtomic(tmp / "checkpoint.json", j.dump(2) + "\n");
  syncTree(tmp);
  fs::rename(tmp, final_folder, ec);
  if (ec) throw IoError(final_folder.string() + ": cannot rename checkpoint folder: " + ec.message());
  syncPath(root);
  const Json manifest{{"format", kFormat},
                      {"version", info.version},
                      {"folder", fs::relative(final_folder, state).generic_string()},
                      {"tasks_done", info.tasks_done},
                      {"time", info.time}};
  writeFileAtomic(state / "checkpoint.json", manifest.dump(2) + "\n");
  info.folder = fs::absolute(final_folder);
  info.store_files = 0;
  for (const auto& f : files)
    if (isStoreFile(f.get<std::string>())) ++info.store_files;
}

CheckpointInfo commitCheckpoint(const fs::path& state, const learn::Method& method, int version, int tasks_done,
                                int last_seq, const std::string& last_attempt) {
  CheckpointInfo info;
  info.version = version;
  info.tasks_done = tasks_done;
  info.last_seq = last_seq;
  info.last_attempt = last_attempt;
  writeCheckpoint(state, method, info);  // the commit point
  pruneCheckpoints(state, info.version);
  return info;
}

void restoreStore(const fs::path& state, const std::optional<CheckpointInfo>& info) {
  const fs::path store = state / "store";
  makeDirectories(store);
  std::set<fs::path> wanted;  // relative: a fleet's stores are subfolders
  if (info && fs::exists(info->folder / "store"))
    for (const auto& e : fs::recursive_directory_iterator(info->folder / "store"))
      if (e.is_regular_file()) wanted.insert(fs::relative(e.path(), info->folder / "store"));
  std::vector<fs::path> unwanted;
  for (const auto& e : fs::recursive_directory_iterator(store)) {
    if (e.is_directory() && !e.is_symlink()) continue;
    const fs::path rel = fs::relative(e.path(), store);
    if (wanted.count(rel) == 0 || !sameFile(e.path(), info->folder / "store" / rel)) unwanted.push_back(e.path());
  }
  for (const auto& p : unwanted) {
    std::error_code ec;
    fs::remove_all(p, ec);
  }
  for (const auto& rel : wanted)
    if (!fs::exists(store / rel)) {
      makeDirectories((store / rel).parent_path());
      linkOrCopy(info->folder / "store" / rel, store / rel);
    }
  for (const auto& e : fs::recursive_directory_iterator(store))
    if (e.is_directory()) syncPath(e.path());
  syncPath(store);
}

void loadCheckpoint(const CheckpointInfo& info, learn::Method& method) { method.loadState(info.folder / "method"); }

std::optional<Eigen::VectorXd> checkpointInitialisation(const CheckpointInfo& info) {
  if (!fs::exists(info.folder / "init.vec")) return std::nullopt;
  return readVectorFile(info.folder / "init.vec");
}

void verifyCheckpoint(const CheckpointInfo& info) {
  for (const auto& e : fs::recursive_directory_iterator(info.folder)) {
    if (!e.is_regular_file()) continue;
    if (e.path().extension() == ".vec") (void)readVectorFile(e.path());
  }
  std::set<fs::path> folders;  // the store, or a fleet's store per subfolder
  for (const auto& rel : storeFiles(info.folder / "store")) folders.insert((info.folder / "store" / rel).parent_path());
  for (const auto& folder : folders) {
    const learn::ExperienceStore store(folder);  // reads every header
    for (auto key : store.keys()) (void)store.loadSkilled(key);
  }
}

void pruneCheckpoints(const fs::path& state, int keep_version) {
  const fs::path root = state / "checkpoints";
  if (!fs::exists(root)) return;
  const std::string keep = versionName(keep_version);
  for (const auto& e : fs::directory_iterator(root)) {
    if (e.path().filename().string() == keep) continue;
    std::error_code ec;
    fs::remove_all(e.path(), ec);
  }
}

}  // namespace uabs::service
