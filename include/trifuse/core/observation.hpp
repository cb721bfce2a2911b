// Observation: what the head delivered at one instant. Each part is present only when that
// sensor delivered; an estimator must cope with any of them missing.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "trifuse/core/modality.hpp"

namespace trifuse {

/// A stereo pair, 8-bit BGR, taken at one instant.
struct StereoImages {
  cv::Mat left;
  cv::Mat right;
};

/// The latest range of every ranger (rig order). NaN where the ranger heard no echo.
struct RangeReadings {
  Eigen::VectorXd range_m;  ///< one entry per ranger
  Eigen::VectorXd age_s;    ///< time since that reading was taken (>= 0); NaN when there was none
  /// The pings before the latest, newest first: rangers x pings, NaN where that ping heard no
  /// echo or there was no such ping. Empty when the source delivers the latest pings only.
  Eigen::MatrixXd previous_range_m;
  Eigen::MatrixXd previous_age_s;  ///< their ages (same shape); NaN where there was no ping
};

/// A window of relative pressures (still-water baseline removed), oldest sample first.
struct PressureWindow {
  Eigen::MatrixXd p_rel_pa;  ///< ports x samples
  double period_s = 0.5;     ///< time between consecutive columns
  /// Time of the sample in column c is t_end_s - (cols - 1 - c) * period_s.
  double t_end_s = 0.0;
};

/// The shape of pressure window an estimator reads: `samples` columns `period_s` apart, the last
/// at the observation's time. The data layer cuts windows to it (Estimator::pressure_window()).
struct PressureWindowShape {
  int samples = 64;
  double period_s = 0.5;

  bool operator==(const PressureWindowShape& o) const { return samples == o.samples && period_s == o.period_s; }
  bool operator!=(const PressureWindowShape& o) const { return !(*this == o); }
  bool operator<(const PressureWindowShape& o) const {
    return samples != o.samples ? samples < o.samples : period_s < o.period_s;
  }
};

/// One instant of sensing.
struct Observation {
  double t_s = 0.0;     ///< time since the start of the record
  std::string source;   ///< where it came from (e.g. the dataset case id); informational
  std::optional<StereoImages> stereo;
  std::optional<RangeReadings> ranges;
  std::optional<PressureWindow> pressure;

  /// The modalities this observation carries.
  Modalities available() const;
};

}  // namespace trifuse
