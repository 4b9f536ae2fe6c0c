// Capturing stderr into a file while embedded libsumo starts or loads.
#include "stderr_capture.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "internal.hpp"

namespace uabs::traffic::sumo_detail {

StderrCapture::StderrCapture(const std::string& file) : file_(file) {
  std::fflush(stderr);
  saved_ = ::dup(2);
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (saved_ >= 0 && fd >= 0) ::dup2(fd, 2);
  if (fd >= 0) ::close(fd);
}

std::string StderrCapture::finish(bool echo) {
  if (saved_ < 0) return {};
  std::fflush(stderr);
  std::cerr.flush();
  ::dup2(saved_, 2);
  ::close(saved_);
  saved_ = -1;
  std::string text = fileText(file_);
  if (echo && !text.empty()) {
    [[maybe_unused]] const ssize_t n = ::write(2, text.data(), text.size());
  }
  return text;
}

}  // namespace uabs::traffic::sumo_detail
