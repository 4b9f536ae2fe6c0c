// Binary records: byte reader/writer, FNV-1a hash, parameter vector files.
#include "uabs/core/binary_io.hpp"

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"

namespace uabs {

namespace {
constexpr std::string_view kVectorMagic = "UABSVEC1";
constexpr std::uint32_t kVectorVersion = 1;
}  // namespace

void ByteReader::getBytes(void* out, std::size_t n) {
  if (n > remaining()) throw IoError(source_ + ": truncated (wanted " + std::to_string(n) + " more bytes)");
  std::memcpy(out, bytes_.data() + pos_, n);
  pos_ += n;
}

std::string ByteReader::getString() {
  const auto n = get<std::uint32_t>();
  if (n > remaining()) throw IoError(source_ + ": truncated string");
  std::string s(bytes_.substr(pos_, n));
  pos_ += n;
  return s;
}

void ByteReader::seek(std::size_t pos) {
  if (pos > bytes_.size()) throw IoError(source_ + ": offset beyond the end");
  pos_ = pos;
}

void ByteReader::expectHeader(std::string_view magic, std::uint32_t version) {
  char tag[8] = {};
  if (remaining() < 12) throw IoError(source_ + ": too short to be a " + std::string(magic) + " file");
  getBytes(tag, 8);
  if (std::string_view(tag, 8) != magic)
    throw IoError(source_ + ": not a " + std::string(magic) + " file (bad magic)");
  const auto v = get<std::uint32_t>();
  if (v != version)
    throw IoError(source_ + ": format version " + std::to_string(v) + ", this build reads version " +
                  std::to_string(version));
}

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h) noexcept {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

void writeVectorFile(const std::filesystem::path& path, const Eigen::VectorXd& v) {
  ByteWriter w;
  w.putBytes(kVectorMagic.data(), 8);
  w.put(kVectorVersion);
  w.put(static_cast<std::uint64_t>(v.size()));
  w.putBytes(v.data(), static_cast<std::size_t>(v.size()) * sizeof(double));
  writeFileAtomic(path, w.bytes());
}

Eigen::VectorXd readVectorFile(const std::filesystem::path& path) {
  const std::string bytes = readFile(path);
  ByteReader r(bytes, path.string());
  r.expectHeader(kVectorMagic, kVectorVersion);
  const auto n = r.get<std::uint64_t>();
  if (n * sizeof(double) != r.remaining()) throw IoError(path.string() + ": length does not match its header");
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  r.getBytes(v.data(), n * sizeof(double));
  return v;
}

}  // namespace uabs
