// Trainer: the paper's recipe over a SampleCache (TrainOptions): smooth-L1 loss per state with
// lambda weights, SGD with momentum (or AdamW), a step (or one-cycle) learning rate, seeded
// shuffled batches with augmentation, validation each epoch, early stopping, and an atomic
// checkpoint after every epoch, from which a run resumes bit-identically. Private to src/learned.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "learned/checkpoint.hpp"
#include "learned/network.hpp"
#include "trifuse/learned/sample_cache.hpp"
#include "trifuse/learned/train_progress.hpp"
#include "trifuse/learned/train_options.hpp"

namespace trifuse::learned {

/// Tensors of a batch, viewing the buffers (which must outlive them).
NetworkBatch to_network_batch(BatchBuffers& b, const NetworkConfig& cfg, const SampleLayout& layout);

/// Predictions (p_xn, p_yn, d) of `net` in eval mode for the cache samples `indices`.
std::vector<std::array<float, 3>> predict_samples(TrimodalNet& net, const SampleCache& cache,
                                                  const std::vector<std::size_t>& indices, std::size_t batch_size);

class Trainer {
 public:
  Trainer(NetworkConfig cfg, TrainOptions options, const SamplePreprocessor& pre);

  /// Trains on `train` and validates on `val` (cache indices; val may be empty). With a
  /// `checkpoint_path`, writes a checkpoint after every epoch; with `resume` and an existing
  /// checkpoint there, continues from it (its architecture, recipe and `data_key` must match,
  /// `epochs` and thread counts excepted). Returns the trained network in eval mode: the best
  /// validation epoch's weights under early stopping, else the last epoch's. `meta` receives the
  /// checkpoint's metadata. Throws TrainingStopped when training_stop_flag() was raised.
  TrimodalNet run(const SampleCache& cache, const std::vector<std::size_t>& train, const std::vector<std::size_t>& val,
                  const std::string& checkpoint_path, bool resume, const std::string& data_key,
                  const TrainProgress& progress, CheckpointMeta& meta);

  /// The learning rate at `step` of `steps_per_epoch`-step epochs.
  double learning_rate(int epoch, std::size_t step, std::size_t steps_per_epoch) const;

 private:
  NetworkConfig cfg_;
  TrainOptions opt_;
  const SamplePreprocessor& pre_;
};

/// The recipe as a checkpoint stores it, without the keys a resumed run may change.
std::string recipe_yaml(const TrainOptions& options);

}  // namespace trifuse::learned
