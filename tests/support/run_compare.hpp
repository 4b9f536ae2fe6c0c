#pragma once
// Test support for tests that compare run folders: scratch folders of a test binary
// (removed when every test passed, kept for inspection otherwise), a file's text, and
// JSON Lines without the keys that hold wall times.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace uabs::run_compare {

namespace fs = std::filesystem;
using nlohmann::json;

/// The scratch root of this process for the test binary named `tag`.
inline fs::path scratchRoot(const std::string& tag) {
  return fs::temp_directory_path() / ("uabs_test_" + tag + "_" + std::to_string(::getpid()));
}

/// Registers the removal of `root` after the tests, when every test passed.
inline ::testing::Environment* removeWhenPassed(fs::path root) {
  class RemoveScratch final : public ::testing::Environment {
   public:
    explicit RemoveScratch(fs::path r) : root_(std::move(r)) {}
    void TearDown() override {
      if (::testing::UnitTest::GetInstance()->Passed()) fs::remove_all(root_);
    }

   private:
    fs::path root_;
  };
  return ::testing::AddGlobalTestEnvironment(new RemoveScratch(std::move(root)));
}

/// A fresh path `root`/`name` (its parent exists, it does not).
inline fs::path scratch(const fs::path& root, const std::string& name) {
  const fs::path p = root / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

inline std::string readText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Drops the keys that hold wall or CPU times (they differ from run to run).
inline json withoutWallTimes(json j) {
  static const std::set<std::string> times{"wall_seconds_per_pair", "seconds", "cpu_seconds", "cpu_seconds_per_pair",
                                           "heldout_cpu_seconds", "heldout_cpu_seconds_per_pair"};
  if (j.is_object()) {
    json out = json::object();
    for (auto& [k, v] : j.items())
      if (!times.count(k)) out[k] = withoutWallTimes(v);
    return out;
  }
  if (j.is_array())
    for (auto& v : j) v = withoutWallTimes(v);
  return j;
}

/// A JSON Lines file without wall times.
inline std::vector<json> lines(const fs::path& file) {
  std::vector<json> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(withoutWallTimes(json::parse(line)));
  return out;
}

}  // namespace uabs::run_compare
