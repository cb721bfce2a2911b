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

namespace trifuse {

/// True when `C` is a usable covariance: finite, symmetric and positive definite. The one test
/// the contract, fusion gating and coverage95 all apply.
bool is_finite_spd(const Eigen::Matrix2d& C);

/// Where an estimator's time went for one observation.
struct EstimateTimings {
  double total_ms = 0.0;                                   ///< whole estimate() call
  std::vector<std::pair<std::string, double>> stages_ms;   ///< optional breakdown, in order
};

/// The leader's state as one estimator sees it. When `valid` is false, `invalid_reason` says why
/// (a missing modality, no target in view, a solver that did not converge) and the numbers are
/// meaningless.
struct Estimate {
  bool valid = false;
  std::string invalid_reason;

  Eigen::Vector2d position_world_m = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// Of position_world_m. NaN until the estimator sets it: a valid estimate must carry its own
  /// finite, symmetric positive-definite covariance (never a silent identity).
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::array<double, 3> direction_prob = {1.0 / 3, 1.0 / 3, 1.0 / 3};  ///< P(L), P(S), P(R)
  double d = 0.5;                             ///< the paper's scalar direction, 0 (L) .. 1 (R)
  std::optional<double> heading_rad;  ///< leader heading, from +y toward -x (counter-clockwise), when known
  EstimateTimings timings;

  /// An invalid estimate with its reason.
  static Estimate invalid(std::string reason);
  /// The most probable direction class.
  Direction direction() const;
  /// Normalized coordinates of the paper: x / 2 m, y / 4 m.
  double px_n() const { return position_world_m.x() / 2.0; }
  double py_n() const { return position_world_m.y() / 4.0; }
};

}  // namespace trifuse
