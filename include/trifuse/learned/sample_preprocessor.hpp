// SamplePreprocessor: one Observation to the network's input, the same code for training (the
// sample cache) and inference: the chosen eye's image resized to the input size (RGB, 8 bit), the
// OAFM heatmap of the ranges (quantized to 8 bit, so cache and inference agree exactly), the
// pressure window reduced and scaled (PressureWindowSpec), and the range features
// (heatmap_and_ranges: scaled filtered ranges, then their masks).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "trifuse/core/ground_truth.hpp"
#include "trifuse/core/observation.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/learned/network_config.hpp"
#include "trifuse/learned/oafm.hpp"
#include "trifuse/learned/pressure_window.hpp"

namespace trifuse::learned {

/// Sizes of one preprocessed sample (0 for a part the configuration does not use).
struct SampleLayout {
  int size_px = 0;
  std::size_t rgb_bytes = 0;      ///< 3 x N x N (CHW)
  std::size_t heatmap_bytes = 0;  ///< N x N
  std::size_t pressure_values = 0;
  std::size_t range_values = 0;

  bool operator==(const SampleLayout& o) const {
    return size_px == o.size_px && rgb_bytes == o.rgb_bytes && heatmap_bytes == o.heatmap_bytes &&
           pressure_values == o.pressure_values && range_values == o.range_values;
  }
};

/// One sample, ready to be copied into a batch.
struct PreprocessedSample {
  std::vector<std::uint8_t> rgb;      ///< CHW, R G B
  std::vector<std::uint8_t> heatmap;  ///< the attention channel times 255, rounded
  std::vector<float> pressure;        ///< ports x samples, row-major
  std::vector<float> ranges;          ///< range features
  std::array<float, 3> target{};      ///< p_xn, p_yn, d
};

/// Floats of a sample's image tensor: (3 + heatmap) x N x N, or 0 without the image branch.
std::size_t image_floats(const SampleLayout& layout);
/// A sample's image tensor (RGB, then the heatmap when present; values / 255): the one
/// conversion that training batches and inference share.
void decode_image(const SampleLayout& layout, const std::uint8_t* rgb, const std::uint8_t* heatmap, float* out);

/// The network's targets for a truth: (x / 2 m, y / 4 m, d) as the paper normalizes them.
std::array<float, 3> network_target(const GroundTruth& truth);

class SamplePreprocessor {
 public:
  /// Throws ConfigError when the configuration is invalid or does not fit the rig (ranger or
  /// port counts).
  /// With `range_consensus`, measured_ranges() reads each ranger's consensus of its fresh pings.
  SamplePreprocessor(const NetworkConfig& cfg, const SensorRig& rig, bool range_consensus = false);

  const NetworkConfig& config() const { return cfg_; }
  const SampleLayout& layout() const { return layout_; }
  const PressureWindowSpec& pressure_window() const { return pressure_; }
  const Oafm& oafm() const { return oafm_; }

  /// The observation's ranges in rig order (NaN where none), or all NaN without the modality;
  /// with range_consensus each ranger's consensus_ranges() reading (its latest ping when the
  /// previous pings are malformed).
  Eigen::VectorXd measured_ranges(const Observation& obs) const;
  /// The image and pressure parts of `obs` into `out` (sized to the layout). Throws ModelError
  /// naming the missing or malformed part.
  void preprocess_sensors(const Observation& obs, PreprocessedSample& out) const;
  /// The heatmap and range features of `ranges` (rig order, NaN where none) into `out`.
  void preprocess_ranges(const Eigen::VectorXd& ranges, PreprocessedSample& out) const;
  /// Both, with the observation's measured ranges.
  PreprocessedSample preprocess(const Observation& obs) const;
  /// Everything the preprocessing depends on (input and oafm sections, variant switches, rig), as
  /// YAML text: part of a sample cache's key.
  std::string preprocessing_id() const;

 private:
  NetworkConfig cfg_;
  bool range_consensus_ = false;
  std::string rig_yaml_;
  Oafm oafm_;
  PressureWindowSpec pressure_;
  SampleLayout layout_;
};

}  // namespace trifuse::learned
