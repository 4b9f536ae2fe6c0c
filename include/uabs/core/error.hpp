#pragma once
/// \file error.hpp
/// Error types. Every message names the file and the field (or object) at fault, so a
/// user can fix the input without reading the source.

#include <stdexcept>
#include <string>

namespace uabs {

/// Base of every error the project throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration or task file that is malformed, has an unknown key or a value out of
/// range. what() reads "<file>: <key>: <message>".
class ConfigError : public Error {
 public:
  ConfigError(std::string file, std::string key, const std::string& message)
      : Error(compose(file, key, message)), file_(std::move(file)), key_(std::move(key)) {}

  const std::string& file() const noexcept { return file_; }
  const std::string& key() const noexcept { return key_; }

 private:
  static std::string compose(const std::string& file, const std::string& key, const std::string& message) {
    std::string s = file.empty() ? std::string("<config>") : file;
    if (!key.empty()) s += ": " + key;
    return s + ": " + message;
  }
  std::string file_;
  std::string key_;
};

/// A file that cannot be read or written.
class IoError : public Error {
 public:
  using Error::Error;
};

/// A failure of the traffic simulator (SUMO missing, died, unknown edge, ...).
class SimulationError : public Error {
 public:
  using Error::Error;
};

}  // namespace uabs
