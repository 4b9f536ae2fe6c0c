#pragma once
/// \file binary_io.hpp
/// Little-endian binary records with a magic tag and a format version, for parameter
/// vectors (checkpoints), stored experience and traffic traces. Readers check the tag,
/// the version and the length, and name the file when anything is off. Values are written
/// in the host's byte order: the formats assume a little-endian host.

#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace uabs {

/// Appends plain values to a byte buffer.
class ByteWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&value);
    bytes_.append(p, sizeof(T));
  }
  void putBytes(const void* data, std::size_t n) { bytes_.append(static_cast<const char*>(data), n); }
  void putString(std::string_view s) {
    put(static_cast<std::uint32_t>(s.size()));
    bytes_.append(s.data(), s.size());
  }
  void reserve(std::size_t n) { bytes_.reserve(n); }
  const std::string& bytes() const noexcept { return bytes_; }
  std::size_t size() const noexcept { return bytes_.size(); }
  /// Hands the buffer over (the writer is empty afterwards).
  std::string release() noexcept { return std::move(bytes_); }

 private:
  std::string bytes_;
};

/// Reads plain values from a byte buffer; throws IoError naming `source` when short.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::string source) : bytes_(bytes), source_(std::move(source)) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    getBytes(&value, sizeof(T));
    return value;
  }
  void getBytes(void* out, std::size_t n);
  std::string getString();
  void seek(std::size_t pos);
  std::size_t position() const noexcept { return pos_; }
  std::size_t remaining() const noexcept { return bytes_.size() - pos_; }
  const std::string& source() const noexcept { return source_; }
  /// Checks an 8-byte magic tag and a uint32 version; throws IoError naming the file.
  void expectHeader(std::string_view magic, std::uint32_t version);

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
  std::string source_;
};

/// FNV-1a 64 hash (checksums and file names).
std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = 0xcbf29ce484222325ULL) noexcept;

/// A parameter vector theta on disk ("UABSVEC1", version 1, n, n doubles); atomic write.
void writeVectorFile(const std::filesystem::path& path, const Eigen::VectorXd& v);
Eigen::VectorXd readVectorFile(const std::filesystem::path& path);

}  // namespace uabs
