// The typed errors trifuse throws. Every one derives from trifuse::Error and names the file, key
// or sample that caused it. The library never calls exit(); the CLI maps these to exit codes.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace trifuse {

/// Base of every exception thrown by trifuse.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// A configuration (YAML file, --set override, options struct) is malformed or invalid.
/// Carries every problem found, one line each, so a user fixes them all in one pass.
class ConfigError : public Error {
 public:
  explicit ConfigError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

/// A dataset on disk is missing, truncated or inconsistent; the message names the file and line.
class DataError : public Error {
 public:
  using Error::Error;
};

/// A learned model cannot be built, loaded or run (shape mismatch, bad checkpoint).
class ModelError : public Error {
 public:
  using Error::Error;
};

}  // namespace trifuse
