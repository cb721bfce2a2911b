// A validation problem (key path + message) and a collector for them. Options structs return
// every problem at once from validate(), in the style of Ceres' Solver::Options::IsValid.
#pragma once

#include <string>
#include <vector>

namespace trifuse {

/// A number as validation messages print it: the shortest text that reads back as the same
/// double ("0.1", "-3", ".nan").
std::string format_number(double v);

/// One thing wrong with a configuration: the dotted key path and what is wrong with it.
struct Problem {
  std::string key;      ///< dotted path, e.g. "camera.width_px" or "rangers[2].yaw_deg"
  std::string message;  ///< e.g. "must be > 0 (got -3)"
  std::string to_string() const { return key.empty() ? message : key + ": " + message; }
};

/// Collects problems while an options struct validates itself.
class Problems {
 public:
  /// Records `message` under `key` when `ok` is false.
  void require(bool ok, const std::string& key, const std::string& message) {
    if (!ok) list_.push_back({key, message});
  }
  void add(const std::string& key, const std::string& message) { list_.push_back({key, message}); }
  /// Adds the problems of a nested options struct under `key` (its validate() result).
  void nested(const std::string& key, const std::vector<Problem>& child) {
    for (const auto& p : child) list_.push_back({p.key.empty() ? key : key + "." + p.key, p.message});
  }
  const std::vector<Problem>& list() const { return list_; }
  std::vector<Problem> take() { return std::move(list_); }

 private:
  std::vector<Problem> list_;
};

}  // namespace trifuse
