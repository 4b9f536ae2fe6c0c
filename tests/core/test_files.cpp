#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"

namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("uabs_test_files_" + std::to_string(::getpid())) / name;
  fs::create_directories(p.parent_path());
  fs::remove(p);
  return p;
}

TEST(Files, AtomicWriteReplacesAndLeavesNoTemporary) {
  const auto p = scratch("a.json");
  uabs::writeFileAtomic(p, "first");
  uabs::writeFileAtomic(p, "second");
  EXPECT_EQ(uabs::readFile(p), "second");
  for (const auto& entry : fs::directory_iterator(p.parent_path()))
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
}

TEST(Files, AtomicWriteIntoMissingFolderFailsNamingIt) {
  const auto p = scratch("nope") / "x.json";
  try {
    uabs::writeFileAtomic(p, "x");
    FAIL() << "expected IoError";
  } catch (const uabs::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("nope"), std::string::npos);
  }
}

TEST(Files, JsonlAppendsWholeLinesAndCutsATornTail) {
  const auto p = scratch("log.jsonl");
  {
    uabs::JsonlWriter w(p);
    w.write(nlohmann::json{{"a", 1}});
    w.write(nlohmann::json{{"a", 2}});
  }
  {  // simulate a torn last line (as a power loss could leave)
    std::ofstream out(p, std::ios::app);
    out << "{\"a\": 3, \"b";
  }
  {
    uabs::JsonlWriter w(p);
    w.write(nlohmann::json{{"a", 4}});
  }
  std::ifstream in(p);
  std::string line;
  std::vector<int> seen;
  while (std::getline(in, line)) seen.push_back(nlohmann::json::parse(line).at("a").get<int>());
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 4}));
}

TEST(Files, ReadMissingFileNamesIt) {
  try {
    uabs::readFile("/nonexistent/uabs/file.txt");
    FAIL();
  } catch (const uabs::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/uabs/file.txt"), std::string::npos);
  }
}

TEST(Files, ReadJsonLinesKeepsCompleteObjectLinesAndCountsTheOthers) {
  const auto p = scratch("read.jsonl");
  {
    std::ofstream out(p);
    out << "{\"a\": 1}\n\n[1, 2]\nnot json\n{\"a\": 2}\n{\"a\": 3, \"b";  // a torn last line: not yet complete
  }
  int unparsable = 0;
  const auto lines = uabs::readJsonLines(p, unparsable);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].at("a"), 1);
  EXPECT_EQ(lines[1].at("a"), 2);
  EXPECT_EQ(unparsable, 2);  // the array and the text; the empty line and the torn tail are not lines
  EXPECT_TRUE(uabs::readJsonLines(scratch("missing.jsonl"), unparsable).empty());
}

}  // namespace
