// The stereo estimator's model (private to the geometry layer): from a target cluster's
// measurement to an Estimate (offset to the reference point, direction posterior, covariance
// from the stereo error model), and the calibration of that model on training samples.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "stereo_pipeline.hpp"
#include "trifuse/core/estimate.hpp"
#include "trifuse/core/ground_truth.hpp"
#include "trifuse/geometry/stereo_triangulation.hpp"

namespace trifuse::geometry {

/// One training frame the pipeline found a cluster in, with its truth.
struct CalibrationSample {
  ClusterMeasurement cluster;
  GroundTruth truth;
};

/// The shape features of a cluster: the horizontal scatter's anisotropy as
/// ((var_lat - var_depth), 2 cov) / (var_lat + var_depth), i.e. e (cos 2 phi, sin 2 phi) for a
/// principal axis at angle phi from the camera's lateral axis with elongation e in [0, 1]; the
/// lateral skewness (a flank or a frame post on one side); and where the centroid sits in the
/// lateral extent ((centroid - middle) / width, in [-0.5, 0.5]).
Eigen::Vector4d orientation_features(const ClusterMeasurement& m);

/// P(L), P(S), P(R) from the angle of the mount's post pair under the calibration's per-action
/// Gaussians (equal priors), with a uniform share for a wrong pair.
std::array<double, 3> post_direction_posterior(double angle_rad, const StereoCalibration& c);

/// P(L), P(S), P(R) of a cluster (from its post pair when seen, its shape otherwise) under the calibration's class models (equal priors).
std::array<double, 3> direction_posterior(const ClusterMeasurement& m, const StereoCalibration& c);

/// The stereo error model alone, in the camera's horizontal (lateral, depth) frame, unscaled:
/// lateral var (z sigma_px / f)^2 + sigma_m^2, depth var (z^2 sigma_d / (f B))^2 + sigma_m^2.
Eigen::Matrix2d stereo_error_lat_depth(const ClusterMeasurement& m, double sigma_d_px, double sigma_px,
                                       double sigma_m);

/// The Estimate a cluster gives under the calibration.
Estimate estimate_from_cluster(const ClusterMeasurement& m, const StereoCalibration& c);

/// Fits offsets, class models, sigmas and the coverage scale to `samples`. With too few samples
/// per action, that action keeps the defaults.
StereoCalibration calibrate_stereo(const std::vector<CalibrationSample>& samples, const StereoErrorModelOptions& o);

}  // namespace trifuse::geometry
