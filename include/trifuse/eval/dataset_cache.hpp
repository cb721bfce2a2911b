// Datasets of an experiment: a directory as given, or a simulator config run on demand and
// cached under the cache directory by the content hash of its fully resolved config.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "trifuse/eval/experiment_config.hpp"

namespace trifuse::eval {

/// FNV-1a 64-bit hash of `text`, as 16 hex digits.
std::string content_hash(const std::string& text);

struct DatasetCacheOptions {
  std::string cache_dir = "out/cache";
  bool refresh = false;  ///< simulate again even when the cache holds the dataset
  int threads = 0;
};

/// The dataset directory of `spec` (named `name` in the experiment): `dir` resolved against the
/// experiment file, or `<cache_dir>/<name>-<hash>` simulated now when absent (or `refresh`).
/// `progress(done, total)` reports simulated cases.
std::string resolve_dataset(const ExperimentConfig& experiment, const std::string& name, const DatasetSpec& spec,
                            const DatasetCacheOptions& options,
                            const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace trifuse::eval
