// CaseSink: where one recorded (or simulated) case goes, sample by sample. The simulator
// produces into it; the data layer's writer implements it. Neither knows the other.
#pragma once

#include <string>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <yaml-cpp/yaml.h>

#include "trifuse/core/ground_truth.hpp"

namespace trifuse {

/// What is known about a case before its samples: its id, the truth and the environment.
struct CaseHeader {
  std::string id;            ///< e.g. "x040_y070_L"
  GroundTruth truth;         ///< the leader's pose (its initial pose when it moves)
  YAML::Node environment;    ///< free-form mapping: water, temperature_c, current, faults, ...
};

/// Receives the samples of one case in time order per stream. Nothing is visible to readers
/// until commit(); a sink destroyed without commit() leaves no partial case behind.
class CaseSink {
 public:
  virtual ~CaseSink() = default;
  /// One stereo pair (8-bit BGR).
  virtual void add_frame(double t_s, const cv::Mat& left, const cv::Mat& right) = 0;
  /// One ping of ranger `sensor` (rig order); NaN for no echo.
  virtual void add_range(double t_s, int sensor, double range_m) = 0;
  /// One sample of every pressure port, absolute [Pa]; `still_water` marks the baseline segment.
  virtual void add_pressure(double t_s, const Eigen::VectorXd& p_abs_pa, bool still_water) = 0;
  /// The truth at t_s, for a leader that moves (absent for a static leader).
  virtual void add_truth(double t_s, const GroundTruth& truth) = 0;
  /// Publishes the case atomically.
  virtual void commit() = 0;
};

}  // namespace trifuse
