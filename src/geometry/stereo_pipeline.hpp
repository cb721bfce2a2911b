// StereoPipeline (private to the geometry layer): from a stereo pair to the target cluster's
// measurement. Rectification, SGBM, background subtraction against the EnvironmentMap,
// reprojection to a PCL cloud in the world frame, crop, voxel grid, statistical outlier removal,
// Euclidean clustering, the choice of the target cluster, and its summary (centroid, extent,
// orientation tensor). The estimator (stereo_triangulation.cpp) turns that into an Estimate.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "frame_posts.hpp"
#include "trifuse/core/observation.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/geometry/environment_map.hpp"
#include "trifuse/geometry/stereo_triangulation.hpp"

namespace trifuse::geometry {

/// The rectified geometry of one working image size, with the background it predicts. Immutable
/// once built, shared between clones.
struct StereoGeometry {
  cv::Size size;                  ///< working image size
  bool needs_remap = false;       ///< false when rectification is the identity (parallel, undistorted)
  cv::Mat map_left_x, map_left_y, map_right_x, map_right_y;
  double focal_px = 0, cx_px = 0, cy_px = 0, baseline_m = 0;
  int num_disparities = 16;       ///< SGBM search range (multiple of 16)
  Eigen::Isometry3d T_world_rect = Eigen::Isometry3d::Identity();  ///< rectified left camera in the world
  cv::Mat background_disparity_px;  ///< CV_32F, the disparity of the static scene per pixel (0: nothing)

  double disparity_for_depth(double z_m) const { return focal_px * baseline_m / z_m; }
};

/// What the pipeline measured of the chosen cluster.
struct ClusterMeasurement {
  Eigen::Vector3d centroid_world_m = Eigen::Vector3d::Zero();
  double depth_m = 0;            ///< centroid depth along the rectified optical axis
  Eigen::Vector2d lateral_world = Eigen::Vector2d::UnitX();  ///< camera x projected on the world's xy plane (unit)
  Eigen::Vector2d depth_world = Eigen::Vector2d::UnitY();    ///< camera z projected on the world's xy plane (unit)
  double lateral_min_m = 0, lateral_max_m = 0;  ///< extent across the line of sight (camera x at the centroid)
  double height_m = 0;           ///< vertical extent
  Eigen::Matrix2d cov_lat_depth_m2 = Eigen::Matrix2d::Zero();  ///< scatter of (lateral, depth) about the centroid
  double lateral_skew = 0;       ///< third standardized moment of the lateral coordinate
  bool touches_left = false, touches_right = false;  ///< the cluster reaches an image border
  int points = 0;
  double focal_px = 0, baseline_m = 0;  ///< of the working geometry
  std::optional<PostPair> posts;  ///< the mount's two posts either side of the hull, when both are seen
  std::vector<Eigen::Vector4f> points_world_m;  ///< the cluster's points after the voxel grid: world x, y, z [m], grey (diagnostics)
};

/// Outcome of one pair: a measurement, or the reason there is none.
struct PipelineResult {
  std::optional<ClusterMeasurement> cluster;
  std::string reason;
  int foreground_pixels = 0;
  int clusters = 0;
  std::vector<std::pair<std::string, double>> stages_ms;
  std::vector<ClusterMeasurement> candidates;  ///< every cluster (only with keep_images)
  cv::Mat disparity_px;     ///< CV_32F working-size disparity (only with keep_images)
  cv::Mat foreground_mask;  ///< CV_8U, 255 where a pixel passed the background test (only with keep_images)
};

/// Why a pair cannot be used (empty, wrong type, different sizes, wrong aspect ratio), or empty.
std::string check_stereo_images(const StereoImages& images, const PinholeIntrinsics& rig_intrinsics);

class StereoPipeline {
 public:
  StereoPipeline(const SensorRig& rig, const StereoTriangulationOptions& options);
  /// A copy sharing the environment map and the geometries built so far.
  StereoPipeline(const StereoPipeline& other);

  /// Runs the whole pipeline on a checked pair (check_stereo_images returned "").
  PipelineResult run(const StereoImages& images, bool keep_images = false);
  /// The working geometry for an input size (built on first use).
  std::shared_ptr<const StereoGeometry> geometry_for(cv::Size input_size);

 private:
  std::shared_ptr<const StereoGeometry> build_geometry(cv::Size working) const;
  cv::Mat disparity(const StereoGeometry& g, const cv::Mat& left_grey, const cv::Mat& right_grey);

  SensorRig rig_;
  StereoTriangulationOptions options_;
  std::shared_ptr<const EnvironmentMap> environment_;
  std::map<std::pair<int, int>, std::shared_ptr<const StereoGeometry>> geometries_;
};

}  // namespace trifuse::geometry
