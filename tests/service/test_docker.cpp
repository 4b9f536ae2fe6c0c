// No Docker engine runs in CI: check that docker/Dockerfile stays a thin layer over the
// install script CI exercises, and that what it copies and builds exists.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {
std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST(Dockerfile, UsesTheInstallScriptAndServesStateAndSpool) {
  const fs::path root = UABS_SOURCE_DIR;
  const std::string d = read(root / "docker" / "Dockerfile");
  ASSERT_FALSE(d.empty());
  EXPECT_NE(d.find("FROM debian:12"), std::string::npos);
  EXPECT_NE(d.find("COPY tools/install-deps.sh tools/install-deps.sh"), std::string::npos);
  EXPECT_NE(d.find("RUN bash tools/install-deps.sh"), std::string::npos);
  EXPECT_NE(d.find("--target uabs"), std::string::npos);
  EXPECT_NE(d.find("ENTRYPOINT [\"uabs\"]"), std::string::npos);
  EXPECT_NE(d.find("VOLUME [\"/state\", \"/spool\"]"), std::string::npos);
  EXPECT_NE(d.find("CMD [\"serve\", \"--state\", \"/state\", \"--spool\", \"/spool\"]"), std::string::npos);
  EXPECT_TRUE(fs::exists(root / "tools" / "install-deps.sh"));
  EXPECT_TRUE(fs::exists(root / "docker" / "compose.yaml"));
  // No package installs besides the script's.
  EXPECT_EQ(d.find("apt-get install"), std::string::npos);
}
