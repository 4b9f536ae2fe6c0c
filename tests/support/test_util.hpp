#pragma once
// Helpers of the service, tasks and runner tests: scratch folders, JSON Lines checks, task files.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace uabs::test {

/// The scratch folders this test process made, removed when it exits after every test
/// passed (kept for a look when one failed, or with UABS_KEEP_TEST_DIRS set); a forked child
/// that exits removes nothing of its parent's.
struct ScratchFolders {
  pid_t owner = ::getpid();
  std::vector<std::filesystem::path> dirs;
  ~ScratchFolders() {
    if (::getpid() != owner || std::getenv("UABS_KEEP_TEST_DIRS") != nullptr) return;
    if (::testing::UnitTest::GetInstance()->Failed()) return;
    for (const auto& d : dirs) {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
    }
  }
};

inline ScratchFolders& scratchFolders() {
  static ScratchFolders folders;
  return folders;
}

inline std::filesystem::path freshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("uabs_service_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  scratchFolders().dirs.push_back(dir);
  return dir;
}

/// Every line of a JSON Lines file parses (and the file ends with a newline).
inline bool everyLineParses(const std::filesystem::path& file, std::string* bad = nullptr) {
  std::ifstream in(file, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!text.empty() && text.back() != '\n') {
    if (bad) *bad = "no newline at the end of " + file.string();
    return false;
  }
  std::size_t start = 0;
  while (start < text.size()) {
    const auto end = text.find('\n', start);
    const std::string line = text.substr(start, end - start);
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      if (bad) *bad = file.string() + ": " + line.substr(0, 200);
      return false;
    }
    start = end + 1;
  }
  return true;
}

/// The complete lines of a JSON Lines file. A line still being written by a running
/// process (no newline yet) is left out: a reader may see part of a write(2) in progress.
inline std::vector<nlohmann::json> readJsonl(const std::filesystem::path& file) {
  std::vector<nlohmann::json> out;
  std::ifstream in(file, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t start = 0;
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1)
    if (end > start) out.push_back(nlohmann::json::parse(text.substr(start, end - start)));
  return out;
}

/// Writes `text` to folder/name by the spool protocol: a hidden temporary, then rename.
inline void dropFile(const std::filesystem::path& folder, const std::string& name, const std::string& text) {
  const auto tmp = folder / ("." + name + ".part");
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
  }
  std::filesystem::rename(tmp, folder / name);
}

/// A scripted task on the toy area [-20, 20] x [0, 40] with `g` vehicles.
inline std::string scriptedTask(const std::string& id, int g, double speed = 1.0) {
  nlohmann::json vehicles = nlohmann::json::array();
  for (int k = 0; k < g; ++k) {
    std::string name = "v";
    name.append(std::to_string(k));
    vehicles.push_back({{"name", name},
                        {"path", {{-20.0 + 5.0 * k, 0.0}, {-20.0 + 5.0 * k, 40.0}, {20.0, 40.0}}},
                        {"speed_mps", speed},
                        {"start_step", 1 + k}});
  }
  return nlohmann::json{{"kind", "scripted"}, {"id", id}, {"vehicles", vehicles}}.dump();
}

/// Every line of a JSON Lines file, parsed (throws on a torn line).
inline std::vector<nlohmann::json> readJsonLines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<nlohmann::json> out;
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

}  // namespace uabs::test
