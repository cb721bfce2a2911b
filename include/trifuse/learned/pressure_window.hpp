// The pressure window a network reads, defined once (NetworkConfig::input) for training and
// inference: how many columns, how far apart, and how the rig's 10 Hz samples become them
// (decimation, or averaging over each column's period as an anti-alias filter). The spec says
// what to ask the data layer for; reduce() refuses, naming both, any window that does not match.
#pragma once

#include "trifuse/core/observation.hpp"
#include "trifuse/learned/network_config.hpp"

namespace trifuse::learned {

/// A window shape to ask the data layer for (data::ObservationOptions' pressure_window_samples
/// and pressure_period_s).
using PressureWindowRequest = PressureWindowShape;

/// The network's pressure input.
class PressureWindowSpec {
 public:
  /// `rig_rate_hz`: the rig's pressure sample rate (SensorRig::pressure_rate_hz). Throws
  /// ConfigError when averaging is asked for a period that is not a whole number of samples.
  PressureWindowSpec(const InputConfig& input, double rig_rate_hz);

  /// The window the data layer must deliver: the network's own window for decimation, the rig's
  /// native samples covering it for averaging.
  PressureWindowRequest request() const;
  /// Reduces `w` to ports x samples values (row-major, divided by pressure_scale_pa) into `out`.
  /// Accepts a window at the request's period or finer by a whole factor (decimation), or at the
  /// rig's native period (averaging). Throws ModelError naming the expected and the delivered
  /// window otherwise, or when it has the wrong number of ports or too few columns, or non-finite
  /// values.
  void reduce(const PressureWindow& w, float* out) const;

  int ports() const { return ports_; }
  int samples() const { return samples_; }
  double period_s() const { return period_s_; }
  PressureReduction reduction() const { return reduction_; }

 private:
  int ports_, samples_;
  double period_s_, native_period_s_, scale_pa_;
  int native_per_column_;  ///< rig samples per column
  PressureReduction reduction_;
};

}  // namespace trifuse::learned
