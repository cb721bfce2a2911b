// The raw time series of one dataset case, one struct per CSV row kind.
#pragma once

#include <string>

#include <Eigen/Core>

#include "trifuse/core/ground_truth.hpp"

namespace trifuse::data {

/// One row of frames.csv: a stereo pair's time and image paths (relative to the case dir).
struct FrameRow {
  double t_s = 0.0;
  std::string left;
  std::string right;
};

/// One row of acoustic.csv: one ping of one ranger (rig order); NaN range = no echo.
struct RangeRow {
  double t_s = 0.0;
  int sensor = 0;
  double range_m = 0.0;
};

/// One row of pressure.csv: an absolute sample of every port; `still` marks baseline rows.
struct PressureRow {
  double t_s = 0.0;
  bool still = false;
  Eigen::VectorXd p_abs_pa;  ///< one entry per port, rig order
};

/// One row of truth.csv: the state of a moving leader at t_s.
struct TruthRow {
  double t_s = 0.0;
  GroundTruth truth;
};

}  // namespace trifuse::data
