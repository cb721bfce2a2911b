// CaseReader: one case of a dataset, its raw series and the Observations built from them.
// The CSV series are parsed at construction (they are small); images are read lazily, one
// frame at a time.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "trifuse/core/case_sink.hpp"
#include "trifuse/core/ground_truth.hpp"
#include "trifuse/core/observation.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/data/case_series.hpp"
#include "trifuse/data/observation_options.hpp"

namespace trifuse::data {

/// Immutable after construction: every method is const and may be called from several threads
/// at once (load_images and observation only read files).
class CaseReader {
 public:
  /// Reads case `case_id` of the dataset in `dataset_dir` taken with `rig`. Throws DataError
  /// naming the file and line of the first problem (use check_dataset for all of them).
  CaseReader(const std::string& dataset_dir, const std::string& case_id, const SensorRig& rig);

  const CaseHeader& header() const { return header_; }
  const std::string& id() const { return header_.id; }
  /// The case directory.
  const std::string& dir() const { return dir_; }

  std::size_t frame_count() const { return frames_.size(); }
  double frame_time_s(std::size_t frame) const;
  const std::vector<FrameRow>& frames() const { return frames_; }
  const std::vector<RangeRow>& acoustic() const { return acoustic_; }
  const std::vector<PressureRow>& pressure() const { return pressure_; }
  /// Empty for a static leader.
  const std::vector<TruthRow>& truth_series() const { return truth_; }

  /// Mean of the still-water rows per port (the paper's baseline). Throws DataError when the
  /// case has no still-water rows.
  Eigen::VectorXd baseline_pa() const;
  bool has_baseline() const { return still_rows_ > 0; }

  /// The truth at t_s: interpolated from truth.csv (position linear, heading along the shorter
  /// arc, direction of the row at or before t_s; clamped at the ends) when present, else the
  /// case truth.
  GroundTruth truth_at(double t_s) const;

  /// Reads frame `frame`'s stereo pair (8-bit BGR). Throws DataError naming an unreadable image.
  StereoImages load_images(std::size_t frame) const;

  /// The Observation at frame `frame`'s time:
  /// - stereo: that frame's images (when options.camera and options.load_images);
  /// - ranges: the latest ping of each ranger at or before the frame time, with its age; a ranger
  ///   with no ping, or only pings older than max_range_age_s, reads NaN with NaN age; a fresh
  ///   ping that heard no echo reads NaN with its age. Absent when no ranger has a fresh ping.
  ///   The range_history_pings pings before each latest one, while fresh, fill previous_*.
  /// - pressure: ports x window_samples of p - baseline, column c at
  ///   t - (window_samples - 1 - c) * period_s holding the latest sample at or before that time.
  ///   Absent when the window starts before the first sample or the case has no baseline.
  /// Times are compared with a 1 ns tolerance. Observation.source is the case id.
  Observation observation(std::size_t frame, const ObservationOptions& options = {}) const;

 private:
  std::string dir_;
  CaseHeader header_;
  std::size_t port_count_ = 0;
  std::size_t ranger_count_ = 0;
  std::vector<FrameRow> frames_;
  std::vector<RangeRow> acoustic_;
  std::vector<PressureRow> pressure_;
  std::vector<TruthRow> truth_;
  std::size_t still_rows_ = 0;
  Eigen::VectorXd baseline_pa_;
  /// Per ranger: indices into acoustic_ in time order.
  std::vector<std::vector<std::size_t>> pings_by_sensor_;
};

}  // namespace trifuse::data
