// What a training run reports as it goes (per epoch and per batch), and how it is stopped from
// outside (SIGINT): the trainer checks the stop flag after every batch and throws
// TrainingStopped, leaving the last checkpoint (every finished epoch) in place.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>

#include "trifuse/core/error.hpp"

namespace trifuse::learned {

/// One epoch's numbers (the history a checkpoint keeps).
struct EpochRecord {
  int epoch = 0;                ///< 1-based
  double learning_rate = 0.0;   ///< at the epoch's first step
  double train_loss = 0.0;      ///< mean weighted smooth-L1 over the epoch's batches
  double val_loss = 0.0;        ///< NaN without validation
  double val_rmse_x_m = 0.0, val_rmse_y_m = 0.0, val_direction_accuracy = 0.0;
  double samples_per_s = 0.0;
  double seconds = 0.0;
};

/// Hooks for a progress display (all optional).
struct TrainProgress {
  std::function<void(int epoch, int epochs, std::size_t samples)> begin_epoch;
  std::function<void(std::size_t samples, double loss, double samples_per_s)> tick;
  std::function<void(const EpochRecord&)> end_epoch;
};

/// Thrown when a stop was requested: the last checkpoint holds every finished epoch.
class TrainingStopped : public Error {
 public:
  using Error::Error;
};

/// Raised (e.g. from a SIGINT handler: it is lock-free) to stop training after the current batch.
std::atomic<bool>& training_stop_flag();

}  // namespace trifuse::learned
