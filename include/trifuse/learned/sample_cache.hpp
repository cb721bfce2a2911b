// SampleCache: a training set preprocessed exactly once (images decoded, resized, heatmaps built,
// pressure windows cut) and kept in RAM, optionally saved to a file named by its key (the dataset
// and the preprocessing), so later runs never touch JPEG again. BatchLoader draws shuffled
// mini-batches from it by index with worker threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "trifuse/core/labelled_source.hpp"
#include "trifuse/learned/range_sampler.hpp"
#include "trifuse/learned/sample_preprocessor.hpp"

namespace trifuse::learned {

/// Preprocessed samples in flat arrays (sample i at offset i * per-sample size).
class SampleCache {
 public:
  /// Visits `source` once: `workers` threads preprocess the observations as the source delivers
  /// them. With `oafm.acoustic_sampling: paper_gaussian`, the ranges behind each heatmap are drawn
  /// from its case's filtered statistics (cases named by Observation::source) once all are seen.
  /// Throws ModelError naming the sample that cannot be preprocessed.
  static SampleCache build(const LabelledSource& source, const SamplePreprocessor& pre, int workers);
  /// The cache file for (`dataset_key`, preprocessing) in `dir`, reused when present and its key
  /// matches, else built from `source` and saved (atomically).
  static SampleCache open_or_build(const std::string& dir, const std::string& dataset_key,
                                   const LabelledSource& source, const SamplePreprocessor& pre, int workers);
  /// The 16-hex-digit key of a dataset (any string naming its content) and a preprocessing.
  static std::string key(const std::string& dataset_key, const SamplePreprocessor& pre);

  /// Writes the cache to `path` atomically (temporary file, then rename). Throws DataError.
  void save(const std::string& path, const std::string& key) const;
  /// Reads a cache file; nullopt when absent, of another key or layout, or truncated.
  static std::optional<SampleCache> load(const std::string& path, const std::string& key, const SampleLayout& layout);

  std::size_t size() const { return targets_.size() / 3; }
  const SampleLayout& layout() const { return layout_; }
  /// Index of sample i's case in case_ids().
  std::uint32_t case_of(std::size_t i) const { return case_index_[i]; }
  const std::vector<std::string>& case_ids() const { return case_ids_; }
  /// The ranges behind sample i's heatmap (rig order, NaN where filtered out or absent).
  std::vector<float> ranges_used(std::size_t i) const;
  const float* target(std::size_t i) const { return &targets_[3 * i]; }

  /// Writes sample i into batch slot `slot`: image (3 or 4 channels x N x N floats in [0, 1]),
  /// pressure, range features and target, at that slot's offsets.
  void copy_to(std::size_t i, std::size_t slot, float* image, float* pressure, float* ranges, float* target) const;
  /// Floats per sample of the image tensor (channels x N x N; 0 without the image branch).
  std::size_t image_floats() const;

 private:
  SampleLayout layout_;
  std::size_t rangers_ = 0;
  std::vector<std::uint8_t> rgb_, heatmap_;
  std::vector<float> pressure_, range_features_, targets_, ranges_used_;
  std::vector<std::uint32_t> case_index_;
  std::vector<std::string> case_ids_;

  void resize(std::size_t n);
  void put(std::size_t i, const PreprocessedSample& s);
};

/// One mini-batch, as contiguous float arrays ready for the network.
struct BatchBuffers {
  std::size_t size = 0;
  std::vector<float> image, pressure, ranges, target;
  std::vector<std::size_t> indices;  ///< cache indices of the samples, in slot order
};

/// Shuffled mini-batches of a SampleCache, assembled ahead by worker threads. The order depends
/// only on (seed, epoch), never on thread timing.
class BatchLoader {
 public:
  BatchLoader(const SampleCache& cache, std::size_t batch_size, bool shuffle, std::uint64_t seed, int workers);
  /// Batches of the samples `subset` (cache indices) only, e.g. a training or validation part.
  BatchLoader(const SampleCache& cache, std::vector<std::size_t> subset, std::size_t batch_size, bool shuffle,
              std::uint64_t seed, int workers);
  ~BatchLoader();
  BatchLoader(const BatchLoader&) = delete;
  BatchLoader& operator=(const BatchLoader&) = delete;

  /// Starts epoch `epoch` (any unfinished one is abandoned).
  void start_epoch(std::uint64_t epoch);
  /// The next batch of the epoch into `out`; false when the epoch is over. The last may be short;
  /// with shuffle (training) a last batch of a single sample is dropped (BatchNorm cannot train
  /// on one; that sample falls elsewhere in another epoch's order).
  bool next(BatchBuffers& out);
  std::size_t batches_per_epoch() const;
  /// The sample order of `epoch`: a seeded Fisher-Yates permutation of the samples (their cache
  /// order without shuffle).
  std::vector<std::size_t> order(std::uint64_t epoch) const;

 private:
  struct State;
  const SampleCache& cache_;
  std::vector<std::size_t> subset_;
  std::size_t batch_size_;
  bool shuffle_;
  std::uint64_t seed_;
  int workers_;
  std::unique_ptr<State> state_;
  void stop();
};

}  // namespace trifuse::learned
