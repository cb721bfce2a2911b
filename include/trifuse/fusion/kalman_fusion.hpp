// KalmanFusion: a constant-velocity filter over time on top of any member estimator or fusion
// strategy. The harness resets it at the start of every sequence. While the member is invalid
// (data missing) the filter only predicts; each modality has a timeout, and once every modality
// that fed the last accepted update (those its estimate came from, Estimate::modalities) is
// older than its timeout the estimate turns invalid.
// Directions are smoothed by a forward (hidden Markov) filter with a stay probability. The
// member's covariance can be rescaled online from the innovations (`adaptive_noise`), so an
// overconfident member does not make the filter overconfident too. The part of the member's
// error that repeats from frame to frame can be carried as a bias (`error_correlation`, given or
// measured on the training split). By default fit() measures one scale of the filter's own
// covariance that covers 95 % of the training sequences' estimates (`coverage_calibration`).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "trifuse/core/estimator.hpp"
#include "trifuse/core/estimator_registry.hpp"
#include "trifuse/core/problem.hpp"
#include "trifuse/fusion/constant_velocity_filter.hpp"
#include "trifuse/fusion/member_fusion.hpp"

namespace trifuse::fusion {

struct RecordedFrame;  // a member's estimate of one training frame (src/fusion/persistent_error.hpp)

/// Per-modality timeouts [s]: how long after its last accepted update a modality keeps the
/// filter valid by prediction alone.
struct ModalityTimeouts {
  double camera_s = 1.0;
  double acoustic_s = 1.0;
  double pressure_s = 4.0;
  template <class V>
  void fields(V& v) {
    v("camera_s", camera_s, "predict-only time allowed after the last update carrying the camera");
    v("acoustic_s", acoustic_s, "same, for the rangers");
    v("pressure_s", pressure_s, "same, for the pressure array");
  }
};

struct KalmanFusionOptions {
  YAML::Node member = YAML::Node(YAML::NodeType::Map);  ///< {type, name, ...}: the estimator filtered
  double accel_sd_mps2 = 0.05;           ///< white-acceleration process noise per axis
  double initial_velocity_sd_mps = 0.2;  ///< velocity uncertainty at (re)start
  double gate_chi2 = 13.82;              ///< measurement gate (Mahalanobis^2, 2 dof; 99.9 %)
  int max_rejections = 4;                ///< consecutive gated measurements before the track restarts
  double direction_stay = 0.9;           ///< P(same action at the next step) of the direction filter
  ModalityTimeouts timeouts;
  /// Online scale of the member's covariance from the innovations (covariance matching).
  struct AdaptiveNoise {
    int window = 0;             ///< measurements averaged (20 is a good start); 0: off, the scale stays 1
    double min_scale = 1.0;     ///< the member's covariance is never shrunk below this multiple
    double max_scale = 100.0;
    template <class V>
    void fields(V& v) {
      v("window", window, "measurements the noise scale averages over; 0: off");
      v("min_scale", min_scale, "smallest scale of the member's covariance");
      v("max_scale", max_scale, "largest scale of the member's covariance");
    }
  } adaptive_noise;
  /// The share of the member's error that persists over a sequence (ConstantVelocityFilter's
  /// bias): given, or fitted from the training split's sequences. Off by default: with the
  /// coverage calibration below, the white filter was both closer and as honest on static and
  /// on moving leaders (docs/estimators.md, "kalman").
  struct ErrorCorrelation {
    double fraction = 0.0;   ///< share rho of the member's covariance that is a slow bias, [0, 0.9]
    double time_s = 60.0;    ///< its correlation time
    bool calibrate = false;  ///< fit() measures `fraction` on the training sequences (replacing it)
    int frames_per_sequence = 10;  ///< the first frames of each training sequence it measures on (0: all)
    template <class V>
    void fields(V& v) {
      v("fraction", fraction, "share of the member's covariance that is a slowly varying bias, in [0, 0.9]");
      v("time_s", time_s, "correlation time of that bias [s]");
      v("calibrate", calibrate, "fit() measures the fraction on the training sequences, replacing `fraction`");
      v("frames_per_sequence", frames_per_sequence, "first frames of each training sequence it is measured on (0: all)");
    }
  } error_correlation;
  /// A scale of the filter's own position covariance, so that 95 % of its estimates on the
  /// training sequences hold the truth inside their 95 % ellipse: fit() replays the filter over
  /// the member's estimates there. It covers what the filter's model leaves out (a member's
  /// errors that are neither white nor the bias above, jumps between its members' modes).
  struct CoverageCalibration {
    double scale = 1.0;      ///< multiplies the covariance of every estimate
    bool calibrate = true;   ///< fit() measures `scale` on the training sequences (replacing it)
    int frames_per_sequence = 0;  ///< the first frames of each training sequence it replays (0: all)
    double min_scale = 1.0;       ///< the measured scale is clamped to [min_scale, max_scale]
    double max_scale = 1000.0;
    template <class V>
    void fields(V& v) {
      v("scale", scale, "multiplies the filter's position covariance in every estimate");
      v("calibrate", calibrate, "fit() sets `scale` so that 95 % of the training sequences' estimates are covered");
      v("frames_per_sequence", frames_per_sequence, "first frames of each training sequence replayed (0: all)");
      v("min_scale", min_scale, "smallest scale fit() may set");
      v("max_scale", max_scale, "largest scale fit() may set");
    }
  } coverage_calibration;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("member", member, "the estimator or strategy to filter: {type: ..., name: ...}");
    v("accel_sd_mps2", accel_sd_mps2, "white-acceleration process noise [m/s^2]");
    v("initial_velocity_sd_mps", initial_velocity_sd_mps, "velocity uncertainty at start [m/s]");
    v("gate_chi2", gate_chi2, "innovation gate, Mahalanobis^2 (2 dof)");
    v("max_rejections", max_rejections, "consecutive gated measurements before the track restarts");
    v("direction_stay", direction_stay, "probability the action stays the same from one step to the next");
    v("timeouts", timeouts, "per-modality predict-only time limits [s]");
    v("adaptive_noise", adaptive_noise, "online scale of the member's covariance from the innovations");
    v("error_correlation", error_correlation, "the member's error that persists over a sequence, carried as a bias");
    v("coverage_calibration", coverage_calibration, "a scale of the filter's covariance, measured on the training sequences");
  }
};

class KalmanFusion : public MemberFusion {
 public:
  KalmanFusion(const EstimatorSpec& spec, KalmanFusionOptions options);
  void reset() override;
  std::unique_ptr<Estimator> clone() const override;
  /// The options with the member's fitted config, and the bias fraction and covariance scale in
  /// use with their calibration off.
  YAML::Node fitted_config(const std::string& dir) const override;
  /// Fits the member, then runs it once over each training sequence: error_correlation.calibrate
  /// sets the bias fraction to the share of its normalized error common to a sequence, and then
  /// coverage_calibration.calibrate replays the filter over those estimates and sets its scale.
  void fit(const LabelledSource& train) override;
  /// The bias fraction in use (calibrated by fit(), or as configured).
  double error_correlation_fraction() const { return options_.error_correlation.fraction; }
  /// The covariance scale in use (calibrated by fit(), or as configured).
  double coverage_scale() const { return options_.coverage_calibration.scale; }

 protected:
  Estimate fuse(const Observation& obs) override;

 private:
  KalmanFusion(const KalmanFusion& other, std::unique_ptr<Members> member);
  /// One step of the filter at t_s with the member's estimate `m` of an observation carrying `available`.
  Estimate track(double t_s, Modalities available, const Estimate& m);
  bool accept(double t_s, Modalities available, const Estimate& m);
  double timeout_after(Modalities m) const;
  Estimate output(const Estimate& m) const;
  /// The scale that puts 95 % of the filter's estimates over `sequences` inside their ellipse,
  /// measured with the current scale applied (fit() sets it to 1 first).
  double measure_coverage_scale(const std::vector<std::vector<RecordedFrame>>& sequences);

  Estimator& member();
  KalmanFusionOptions options_;
  ConstantVelocityFilter filter_;
  double last_t_s_ = 0.0;
  bool started_ = false;
  double valid_until_s_ = -1.0;  ///< time the last accepted update's modalities time out
  int rejections_ = 0;
  Modalities fed_;  ///< the modalities of the last accepted update
  std::array<double, 3> direction_ = {1.0 / 3, 1.0 / 3, 1.0 / 3};
};

void register_kalman_fusion(EstimatorRegistry& registry);

}  // namespace trifuse::fusion
