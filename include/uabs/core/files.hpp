#pragma once
/// \file files.hpp
/// Crash-safe file output: atomic whole-file replacement, fsync and crash-safe moves, and
/// append-only JSON Lines.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace uabs {

/// Replaces `path` with `content` atomically: write a temporary file in the same folder,
/// fsync it, rename it over `path`, fsync the folder. After a crash at any moment `path`
/// holds either the old or the new content, never a mixture.
void writeFileAtomic(const std::filesystem::path& path, std::string_view content);

/// Reads a whole file; throws IoError naming the file.
std::string readFile(const std::filesystem::path& path);

/// Creates a folder and its parents; throws IoError naming it.
void makeDirectories(const std::filesystem::path& path);

/// fsyncs a file or folder (no error if it cannot be opened).
void syncPath(const std::filesystem::path& path);

/// Moves a file (rename; across file systems: copy, fsync, rename, unlink); creates the
/// target's folder. Throws IoError naming the files.
void moveFile(const std::filesystem::path& from, const std::filesystem::path& to);

/// The complete JSON object lines of a JSON Lines file (a running process may be in the
/// middle of writing the last one); `unparsable` counts the others. A missing file has none.
std::vector<nlohmann::ordered_json> readJsonLines(const std::filesystem::path& file, int& unparsable);

/// Appends JSON objects as lines. Each line goes to the kernel in one write(2), so a
/// killed process never leaves half a line behind its last complete line; on open, a
/// partial last line left by an earlier crash (e.g. power loss) is cut off.
class JsonlWriter {
 public:
  JsonlWriter() = default;
  explicit JsonlWriter(const std::filesystem::path& path);
  ~JsonlWriter();
  JsonlWriter(JsonlWriter&& other) noexcept;
  JsonlWriter& operator=(JsonlWriter&& other) noexcept;
  JsonlWriter(const JsonlWriter&) = delete;
  JsonlWriter& operator=(const JsonlWriter&) = delete;

  bool isOpen() const noexcept { return fd_ >= 0; }
  const std::filesystem::path& path() const noexcept { return path_; }

  void write(const nlohmann::ordered_json& line);
  void write(const nlohmann::json& line);
  void writeRaw(std::string_view line_without_newline);
  /// fsync: the lines written so far survive a power loss too.
  void sync();
  void close();

 private:
  int fd_ = -1;
  std::filesystem::path path_;
};

}  // namespace uabs
