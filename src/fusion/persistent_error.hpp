// The share of an estimator's error that persists over a sequence, measured on labelled
// sequences: the between-sequence part of its errors, whitened by its own covariance (a one-way
// analysis of variance). The kalman strategy carries that share as a bias (error_correlation).
#pragma once

#include "trifuse/core/estimator.hpp"
#include "trifuse/core/labelled_source.hpp"

namespace trifuse::fusion {

/// Runs the fitted `e` over `train` in order, reset at each new observation source (a sequence),
/// whitens each valid estimate's error by its covariance, n = L^-1 (p - truth), and returns
/// sigma_b^2 / (sigma_b^2 + sigma_w^2) of n over the sequences, clamped to [0, 0.9]. 0 with fewer
/// than two sequences or no repeated frames. `e` is reset again at the end. With
/// `frames_per_sequence` > 0 only that many first frames of each sequence are estimated.
double persistent_error_fraction(Estimator& e, const LabelledSource& train, std::size_t frames_per_sequence = 0);

}  // namespace trifuse::fusion
