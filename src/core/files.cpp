// Crash-safe file output: atomic writes, fsync, moves, JSON Lines.
#include "uabs/core/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "uabs/core/error.hpp"

namespace uabs {

namespace fs = std::filesystem;

std::vector<nlohmann::ordered_json> readJsonLines(const fs::path& file, int& unparsable) {
  std::vector<nlohmann::ordered_json> out;
  std::ifstream in(file, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t start = 0;
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
    const std::string line = text.substr(start, end - start);
    if (line.empty()) continue;
    auto j = nlohmann::ordered_json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      ++unparsable;
      continue;
    }
    out.push_back(std::move(j));
  }
  return out;
}

namespace {

std::string errnoText() { return std::strerror(errno); }

void writeAll(int fd, std::string_view data, const fs::path& path) {
  const char* p = data.data();
  std::size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(path.string() + ": write failed: " + errnoText());
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void syncFolder(const fs::path& folder) {
  const int dfd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace

void writeFileAtomic(const fs::path& path, std::string_view content) {
  const fs::path folder = path.parent_path();
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(tmp.string() + ": cannot create: " + errnoText());
  try {
    writeAll(fd, content, tmp);
    if (::fsync(fd) != 0) throw IoError(tmp.string() + ": fsync failed: " + errnoText());
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = errnoText();
    ::unlink(tmp.c_str());
    throw IoError(path.string() + ": rename failed: " + why);
  }
  syncFolder(folder);
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void makeDirectories(const fs::path& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw IoError(path.string() + ": cannot create folder: " + ec.message());
}

void syncPath(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

void moveFile(const fs::path& from, const fs::path& to) {
  makeDirectories(to.parent_path());
  std::error_code ec;
  fs::rename(from, to, ec);
  if (!ec) {
    syncPath(to.parent_path());
    syncPath(from.parent_path());
    return;
  }
  if (ec != std::errc::cross_device_link) throw IoError(from.string() + ": cannot move to " + to.string() + ": " + ec.message());
  // Across file systems, what was there moves, never what it points to: a symbolic link
  // is made again as a link, a FIFO as a FIFO.
  struct stat st {};
  if (::lstat(from.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    fs::remove(to, ec);
    if (S_ISLNK(st.st_mode)) {
      fs::create_symlink(fs::read_symlink(from), to, ec);
    } else if (S_ISFIFO(st.st_mode)) {
      if (::mkfifo(to.c_str(), st.st_mode & 0777) != 0) ec = std::error_code(errno, std::generic_category());
    } else {
      ec = std::make_error_code(std::errc::not_supported);
    }
    if (ec) throw IoError(from.string() + ": cannot move to " + to.string() + ": " + ec.message());
    syncPath(to.parent_path());
    fs::remove(from, ec);
    return;
  }
  const fs::path tmp = to.string() + ".tmp";
  fs::copy_file(from, tmp, fs::copy_options::overwrite_existing, ec);
  if (ec) throw IoError(from.string() + ": cannot copy to " + tmp.string() + ": " + ec.message());
  syncPath(tmp);
  fs::rename(tmp, to, ec);
  if (ec) throw IoError(tmp.string() + ": cannot rename to " + to.string() + ": " + ec.message());
  syncPath(to.parent_path());
  fs::remove(from, ec);
}

JsonlWriter::JsonlWriter(const fs::path& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(path.string() + ": cannot open for appending: " + errnoText());
  // Cut a torn last line (only possible after a power loss or a full disk).
  const off_t size = ::lseek(fd_, 0, SEEK_END);
  if (size > 0) {
    off_t pos = size;
    char c = 0;
    if (::pread(fd_, &c, 1, pos - 1) == 1 && c != '\n') {
      while (pos > 0) {
        if (::pread(fd_, &c, 1, pos - 1) != 1) break;
        if (c == '\n') break;
        --pos;
      }
      if (::ftruncate(fd_, pos) != 0) throw IoError(path.string() + ": cannot cut torn line: " + errnoText());
    }
  }
}

JsonlWriter::~JsonlWriter() { close(); }

JsonlWriter::JsonlWriter(JsonlWriter&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) { other.fd_ = -1; }

JsonlWriter& JsonlWriter::operator=(JsonlWriter&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    other.fd_ = -1;
  }
  return *this;
}

// Invalid UTF-8 (bytes from a user's file) is replaced, never thrown on: a log line always
// gets written, and always parses.
void JsonlWriter::write(const nlohmann::ordered_json& line) {
  writeRaw(line.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace));
}
void JsonlWriter::write(const nlohmann::json& line) {
  writeRaw(line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

void JsonlWriter::writeRaw(std::string_view line) {
  if (fd_ < 0) throw IoError(path_.string() + ": write to a closed log");
  std::string buf;
  buf.reserve(line.size() + 1);
  buf.append(line);
  buf.push_back('\n');
  writeAll(fd_, buf, path_);
}

void JsonlWriter::sync() {
  if (fd_ >= 0) ::fsync(fd_);
}

void JsonlWriter::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

}  // namespace uabs
