#pragma once
/// \file spool.hpp
/// The spool folder users drop task files into (protocol in serve.hpp / docs/service.md).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace uabs::service {

struct SpoolFile {
  std::filesystem::path path;
  std::string name;
  std::int64_t arrival_ns = 0;  ///< ctime: set by the rename that put the file in place
};

/// True for names the spool never takes: hidden (".x"), in progress (*.tmp, *.part,
/// *.partial, *~), and taken files.
bool isInProgressName(const std::string& name);

/// Regular files of `spool` that are ready, oldest arrival first (ties by name). Files
/// modified less than `settle_s` ago are left for a later scan.
/// `settling`, when given, tells whether a takeable file was left for being younger than
/// `settle_s` (`--exit-when-idle` waits for it).
std::vector<SpoolFile> scanSpool(const std::filesystem::path& spool, double settle_s, bool* settling = nullptr);

/// ".uabs-taken-<seq>-<name>" and back.
std::string takenName(int seq, const std::string& name);
struct TakenName {
  int seq = 0;
  std::string name;
};
std::optional<TakenName> parseTakenName(const std::string& file_name);

/// "<seq>-<name>" with seq zero-padded to 6 digits (names in tasks/ and failed/).
std::string seqName(int seq, const std::string& name);

}  // namespace uabs::service
