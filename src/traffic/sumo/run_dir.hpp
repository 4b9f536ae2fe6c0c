#pragma once
/// \file run_dir.hpp (internal)
/// The folder of a SUMO source's logs (SUMO-free): the configured one, or a private
/// temporary folder removed with its owner.

#include <stdlib.h>

#include <filesystem>
#include <string>
#include <system_error>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"

namespace uabs::traffic::sumo_detail {

/// A private folder for SUMO's logs, removed with its owner.
class RunDir {
 public:
  explicit RunDir(const std::string& configured) {
    if (configured.empty()) {
      std::string tmpl = (std::filesystem::temp_directory_path() / "uabs-sumo-XXXXXX").string();
      if (::mkdtemp(tmpl.data()) == nullptr) throw IoError(tmpl + ": cannot create a temporary folder for SUMO's logs");
      path_ = tmpl;
      owned_ = true;
    } else {
      makeDirectories(configured);
      path_ = std::filesystem::absolute(configured).lexically_normal().string();
    }
  }
  ~RunDir() {
    if (owned_) {
      std::error_code ec;
      std::filesystem::remove_all(path_, ec);
    }
  }
  RunDir(const RunDir&) = delete;
  RunDir& operator=(const RunDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool owned_ = false;
};

}  // namespace uabs::traffic::sumo_detail
