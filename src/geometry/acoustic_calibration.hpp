// Calibration of the acoustic estimator on labelled training data: per-ranger biases and the
// aspect-dependent offset of the body echo, the post echo's bias, and the range-noise model with
// its model-error term, all measured against the truth's pose through the estimator's own model.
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

}  // namespace trifuse::geometry
