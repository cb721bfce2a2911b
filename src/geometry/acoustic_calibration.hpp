// Calibration of the acoustic estimator on labelled training data: per-ranger biases and the
// aspect-dependent offset of the body echo, the post echo's bias, and the range-noise model with
// its model-error term, all measured against the truth's pose through the estimator's own model;
// and the covariance scales that put 95 % of the training errors inside their ellipses.
#pragma once

#include "acoustic_echo_model.hpp"
#include "trifuse/core/labelled_source.hpp"

namespace trifuse::geometry {

/// Calibrates echo biases and noise on `train` (observations with their truth). Returns `start`
/// unchanged (but for echoes_used = 0) when no training echo could be attributed to the leader.
AcousticCalibration calibrate_echoes(const AcousticEchoModel& model, const LabelledSource& train,
                                     const AcousticCalibration& start);

/// The factor that puts 95 % of the squared Mahalanobis errors `d2` inside the 95 % ellipse
/// (scale_to_cover, clamped to [0.2, 50]); 1 when there are fewer than 20 values.
double coverage_scale(std::vector<double> d2);

/// One training estimate's error against its covariance s * within + between: the fits' own
/// covariances, which the factor s scales, and the spread between the mixture's optima, which
/// it does not.
struct MixtureError {
  Eigen::Vector2d error_m = Eigen::Vector2d::Zero();
  Eigen::Matrix2d within_m2 = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d between_m2 = Eigen::Matrix2d::Zero();
};

/// The factor s that puts 95 % of the errors inside the 95 % ellipse of s * within + between:
/// for each error the smallest s that holds it (bisection: its Mahalanobis^2 falls as s grows),
/// then their nearest-rank 95 % quantile, as scale_to_cover takes it. With no spread it is
/// coverage_scale of the errors against `within`. Clamped to [0.2, 50]; 1 with fewer than 20.
double mixture_coverage_scale(const std::vector<MixtureError>& errors);

}  // namespace trifuse::geometry
