// wake_fit's solver: the per-hypothesis Ceres fits and their combination into one estimate
// (private header of the geometry layer, shared by the estimator and its calibration).
#pragma once

#include <array>

#include <Eigen/Core>

#include "wake_features.hpp"
#include "wake_jet_model.hpp"
#include "trifuse/geometry/wake_fit.hpp"

namespace trifuse::geometry::wake {

/// The calibrated constants as the model's parameter block, and back.
std::array<double, kConstCount> pack(const WakeJetConstants& c);
WakeJetConstants unpack(const double* c);

/// The ports of `rig` in the world frame and the options' fixed geometry.
PortGeometry port_geometry(const SensorRig& rig, const WakeFitOptions& o);

/// Residual weights for a window: still-water noise plus the model error, which grows with the
/// observed signal (a weight that does not depend on the fitted pose keeps the cost a least-squares one).
FrameData frame_data(const WindowFeatures& f, const WakeNoise& noise, double model_error_fraction);

/// Heading of each hypothesis [rad]: +turn (L), 0 (S), -turn (R).
double hypothesis_heading_rad(int direction, const WakeFitOptions& o);

/// Fits hypothesis `direction` (0 L, 1 S, 2 R): a coarse search over leader positions whose jets
/// reach the head, then Ceres from the best starts over position, heading and log thrust with
/// the heading and thrust priors; the covariance of (x, y) from ceres::Covariance.
WakeHypothesisFit fit_hypothesis(const PortGeometry& g, const FrameData& f, const double* consts, int direction,
                                 const WakeFitOptions& o);

/// The three fits combined: probabilities from the costs at `temperature`, the mixture's mean
/// and covariance (before the options' covariance scale).
struct WakeSolution {
  std::array<WakeHypothesisFit, 3> fits;
  std::array<double, 3> prob = {0.0, 0.0, 0.0};
  Eigen::Vector2d mean_m = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Zero();
  int best = -1;  ///< -1 when no hypothesis could be fitted
};
WakeSolution combine(const std::array<WakeHypothesisFit, 3>& fits, double temperature);

/// The squared normalized residuals of the jet model (no location offsets) at a hypothesis
/// fit's pose: how well the window fits a wake the model knows.
double fit_residual(const PortGeometry& g, const FrameData& f, const double* consts, int direction,
                    const WakeHypothesisFit& fit);

/// Probabilities from costs: P_h proportional to exp(-(C_h - C_min) / temperature).
std::array<double, 3> cost_probabilities(const std::array<double, 3>& costs, const std::array<bool, 3>& ok,
                                         double temperature);

}  // namespace trifuse::geometry::wake
