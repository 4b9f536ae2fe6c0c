#include "uabs/service/spool_guard.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <ctime>

#include "uabs/core/binary_io.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/utf8.hpp"
#include "uabs/service/spool.hpp"

namespace uabs::service {

namespace fs = std::filesystem;

namespace {

/// The longest prefix of valid UTF-8 `s` that is at most `bytes` long (no cut character).
std::string utf8Prefix(const std::string& s, std::size_t bytes) {
  if (s.size() <= bytes) return s;
  std::size_t n = bytes;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return s.substr(0, n);
}

/// The shortest suffix of valid UTF-8 `s` starting at a character boundary, >= `bytes` or all.
std::string utf8Suffix(const std::string& s, std::size_t bytes) {
  if (s.size() <= bytes) return s;
  std::size_t from = s.size() - bytes;
  while (from < s.size() && (static_cast<unsigned char>(s[from]) & 0xC0) == 0x80) ++from;
  return s.substr(from);
}

bool processAlive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

}  // namespace

std::string escapedName(const std::string& name) {
  std::string out;
  for (std::size_t i = 0; i < name.size();) {
    const auto c = static_cast<unsigned char>(name[i]);
    std::size_t n = 0;  // length of a valid multi-byte character at i
    if (c >= 0x80)
      for (std::size_t k = 2; k <= 4 && i + k <= name.size(); ++k)
        if (isValidUtf8(std::string_view(name).substr(i, k))) {
          n = k;
          break;
        }
    if (n > 0) {
      out.append(name, i, n);
      i += n;
    } else if (c < 0x20 || c == 0x7F || c >= 0x80) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
      ++i;
    } else {
      out += static_cast<char>(c);
      ++i;
    }
  }
  return out;
}

std::string storedSpoolName(const std::string& name, config::Json* note) {
  std::string stored = sanitizeUtf8(name);
  const bool utf8 = stored == name;
  bool shortened = false;
  if (stored.size() > kMaxStoredName) {
    // Keep the ending from its first dot within the last 40 bytes (".osm.xml.gz"), else
    // the last 16 bytes; the start; and a hash of the whole (original) name between.
    std::string tail = utf8Suffix(stored, 40);
    const auto dot = tail.find('.');
    tail = dot != std::string::npos ? tail.substr(dot) : utf8Suffix(stored, 16);
    char hash[24];
    std::snprintf(hash, sizeof hash, "~%016llx", static_cast<unsigned long long>(fnv1a64(name)));
    const std::size_t room = kMaxStoredName - tail.size() - std::string(hash).size();
    stored = utf8Prefix(stored, room) + hash + tail;
    shortened = true;
  }
  if (note != nullptr && (!utf8 || shortened)) {
    if (!note->is_object()) *note = config::Json::object();
    if (!utf8) (*note)["name_utf8"] = false;
    if (shortened) (*note)["name_shortened"] = true;
    (*note)["original_name"] = escapedName(name);
  }
  return stored;
}

void requireRegularTaskFile(const fs::path& file, const std::string& name) {
  struct stat st {};
  if (::lstat(file.c_str(), &st) != 0) return;  // gone: the caller reports that
  if (S_ISREG(st.st_mode)) return;
  std::string what;
  if (S_ISLNK(st.st_mode)) {
    std::error_code ec;
    const auto target = fs::read_symlink(file, ec);
    what = "a symbolic link (to " + sanitizeUtf8(target.string()) +
           "): spool entries must be regular files; links are never followed";
  } else if (S_ISFIFO(st.st_mode)) {
    what = "a FIFO (named pipe), not a regular file: write task files by the spool protocol";
  } else if (S_ISSOCK(st.st_mode)) {
    what = "a socket, not a regular file";
  } else if (S_ISDIR(st.st_mode)) {
    what = "a folder, not a task file";
  } else {
    what = "a device, not a regular file";
  }
  throw ConfigError(name, "", what);
}

bool entryExists(const fs::path& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0;
}

int removeStaleTemporaries(const fs::path& state) {
  int removed = 0;
  for (const fs::path& folder : {state, state / "failed", state / "tasks"}) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(folder, ec)) {
      const std::string name = e.path().filename().string();
      bool stale = false;
      const auto at = name.rfind(".tmp.");
      const bool ours = folder == state || name.find(".reason.json.tmp.") != std::string::npos;
      if (ours && at != std::string::npos && at + 5 < name.size() &&
          name.find_first_not_of("0123456789", at + 5) == std::string::npos) {
        const long pid = std::strtol(name.c_str() + at + 5, nullptr, 10);
        stale = pid != static_cast<long>(::getpid()) && !processAlive(pid);
      } else if (folder != state && name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0) {
        stale = true;  // moveFile's copy across file systems, cut short
      }
      if (!stale || !e.is_regular_file(ec)) continue;
      std::error_code rm;
      if (fs::remove(e.path(), rm)) {
        ++removed;
        spdlog::info("serve: removed {} (a temporary file left by an earlier, killed service)", escapedName(e.path().string()));
      }
    }
  }
  return removed;
}

}  // namespace uabs::service
