#pragma once
/// \file stderr_capture.hpp (internal)
/// Capturing the process's stderr while embedded libsumo starts or loads (SUMO-free; used
/// by the libsumo Api only).

#include <string>

namespace uabs::traffic::sumo_detail {

/// libsumo prints its errors to stderr and may not flush its --error-log when a start
/// fails: while libsumo loads, stderr goes to a file, which is then read (and echoed).
class StderrCapture {
 public:
  explicit StderrCapture(const std::string& file);
  /// Restores stderr; returns what was written meanwhile and echoes it unless `silent`.
  std::string finish(bool echo);
  ~StderrCapture() { finish(true); }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

 private:
  std::string file_;
  int saved_ = -1;
};

}  // namespace uabs::traffic::sumo_detail
