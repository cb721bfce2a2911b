// ProgressBar: a one-line progress display on stderr for long CLI jobs (simulate, dataset check).
// Thread-safe: workers may tick() concurrently. On a terminal it redraws at most ~10 times a
// second; when stderr is not a terminal (logs, CI) it stays quiet and prints one final line.
#pragma once

#include <chrono>
#include <cstddef>
#include <mutex>
#include <memory>
#include <string>

#include "trifuse/eval/bench.hpp"

namespace trifuse::cli {

class ProgressBar {
 public:
  /// `label` names the job ("simulating cases"); `total` is the number of ticks expected.
  ProgressBar(std::string label, std::size_t total);
  ~ProgressBar();  ///< finish()es when not yet finished
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Records `n` more units done.
  void tick(std::size_t n = 1);
  /// Draws the final state and ends the line; later calls do nothing.
  void finish();

  std::size_t done() const;

 private:
  using Clock = std::chrono::steady_clock;
  void draw_locked(bool final);

  std::string label_;
  std::size_t total_;
  std::size_t done_ = 0;
  bool tty_;
  bool finished_ = false;
  Clock::time_point start_;
  Clock::time_point last_draw_;
  mutable std::mutex mutex_;
};

/// The harness's stage reports drawn as one ProgressBar at a time in `bar` (a stage's begin()
/// replaces the bar, end() finishes it).
eval::BenchProgress stage_progress_bars(std::unique_ptr<ProgressBar>& bar);

}  // namespace trifuse::cli
