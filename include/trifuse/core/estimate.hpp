// Estimate: what an estimator says about the leader at one instant.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "trifuse/core/direction.hpp"
#include "trifuse/core/modality.hpp"

namespace trifuse {

/// True when `C` is a usable covariance: finite, symmetric and positive definite. The one test
/// the contract, fusion gating and coverage95 all apply.
bool is_finite_spd(const Eigen::Matrix2d& C);

/// Where an estimator's time went for one observation.
struct EstimateTimings {
  double total_ms = 0.0;                                   ///< whole estimate() call, recalled_ms included
  /// Of total_ms, members' work not redone but recalled from the harness's EstimateMemo (their
  /// original time is charged here, so a pipeline's latency is what it would cost on a vehicle).
  double recalled_ms = 0.0;
  std::vector<std::pair<std::string, double>> stages_ms;   ///< optional breakdown, in order
};

/// Why an estimate is invalid, for code to act on (the human-readable `Estimate::invalid_reason`
/// says the same for people). A dead or broken sensor and a bug in the estimator must never look
/// alike: only kInternalError means the estimator itself failed.
enum class InvalidReason {
  kNone,             ///< the estimate is valid
  kMissingModality,  ///< a modality the estimator requires is absent (the base class checks)
  kBadInput,         ///< a modality is present but unusable: NaN or infinite values where the
                     ///< format has none, wrong image size or type, sensor counts that do not
                     ///< match the rig, a non-finite time, a stuck or saturated sensor
  kNotDetected,      ///< the input is sound, but the leader was not found or could not be fitted
                     ///< (no echo, no wake, no target cluster, a degenerate fit); the default
  kNotReady,         ///< a temporal estimator has no usable state yet: no track, a timeout, or a
                     ///< restart after the observation time went backwards
  kInternalError,    ///< estimate_impl threw: a bug, logged at warn, counted as internal_errors
                     ///< in metrics.json, and a failure of the estimator contract test
};

/// "none", "missing_modality", "bad_input", "not_detected", "not_ready", "internal_error".
const char* to_string(InvalidReason r);

/// The leader's state as one estimator sees it. When `valid` is false, `reason` says why in a
/// code and `invalid_reason` in words (a missing modality, no target in view, a solver that did
/// not converge), and the numbers are meaningless.
struct Estimate {
  bool valid = false;
  InvalidReason reason = InvalidReason::kNone;  ///< kNone exactly when valid
  std::string invalid_reason;

  Eigen::Vector2d position_world_m = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// Of position_world_m. NaN until the estimator sets it: a valid estimate must carry its own
  /// finite, symmetric positive-definite covariance (never a silent identity).
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::array<double, 3> direction_prob = {1.0 / 3, 1.0 / 3, 1.0 / 3};  ///< P(L), P(S), P(R)
  double d = 0.5;                             ///< the paper's scalar direction, 0 (L) .. 1 (R)
  std::optional<double> heading_rad;  ///< leader heading, from +y toward -x (counter-clockwise), when known
  /// The modalities this estimate was computed from: a fusion strategy names those of the
  /// members it kept, and Estimator::estimate() fills in, for an estimator that leaves it empty,
  /// what it reads of what the observation carried. Empty when invalid. A temporal filter times
  /// each modality out from its last contribution.
  Modalities modalities;
  EstimateTimings timings;

  /// An invalid estimate with its reason in words and as a code (by default: not detected).
  static Estimate invalid(std::string reason, InvalidReason code = InvalidReason::kNotDetected);
  /// True when the estimator itself failed (reason is kInternalError).
  bool internal_error() const { return !valid && reason == InvalidReason::kInternalError; }
  /// The most probable direction class.
  Direction direction() const;
  /// Normalized coordinates of the paper: x / 2 m, y / 4 m.
  double px_n() const { return position_world_m.x() / 2.0; }
  double py_n() const { return position_world_m.y() / 4.0; }
};

}  // namespace trifuse
