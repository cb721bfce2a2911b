// A member's estimates over the training sequences, recorded once, and what the kalman strategy
// measures on them: the share of the member's error that persists over a sequence (the
// between-sequence part of its errors, whitened by its own covariance: a one-way analysis of
// variance), carried as the filter's bias (error_correlation).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "trifuse/core/estimator.hpp"
#include "trifuse/core/labelled_source.hpp"

namespace trifuse::fusion {

/// One training frame as the member saw it: what a replay of the filter needs.
struct RecordedFrame {
  double t_s = 0.0;
  Modalities available;
  Estimate estimate;
  Eigen::Vector2d truth_m = Eigen::Vector2d::Zero();
};
using RecordedSequence = std::vector<RecordedFrame>;

/// Runs the fitted `e` over `train` in order, reset at each new observation source (a
/// sequence), and records each estimate with its truth. With `frames_per_sequence` > 0 only that
/// many first frames of each sequence are estimated. `e` is reset again at the end.
std::vector<RecordedSequence> record_sequences(Estimator& e, const LabelledSource& train,
                                               std::size_t frames_per_sequence = 0);

/// Whitens each valid estimate's error by its covariance, n = L^-1 (p - truth), over the first
/// `frames_per_sequence` frames (0: all) of each sequence, and returns sigma_b^2 / (sigma_b^2 +
/// sigma_w^2) of n over the sequences, clamped to [0, 0.9]. 0 with fewer than two sequences or
/// no repeated frames.
double persistent_error_fraction(const std::vector<RecordedSequence>& sequences, std::size_t frames_per_sequence = 0);

/// record_sequences, then persistent_error_fraction of the record.
double persistent_error_fraction(Estimator& e, const LabelledSource& train, std::size_t frames_per_sequence = 0);

}  // namespace trifuse::fusion
