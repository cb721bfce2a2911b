// stereo_triangulation: the leader's position, heading and direction from the stereo pair alone.
//
// Pipeline (src/geometry/stereo_triangulation.cpp): rectify the pair with the rig's intrinsics
// and the two eyes' poses, OpenCV StereoSGBM disparity, subtract the background predicted by
// an EnvironmentMap of the pool (per pixel: the disparity of the first occupied voxel along the
// pixel's ray), reproject the foreground to a pcl::PointCloud in the world frame, crop it to the
// water volume and to a band about the target's depth, voxel grid, statistical outlier removal,
// Euclidean clustering, and pick the cluster that looks like the leader's hull. The centroid
// plus a calibrated offset gives the position (the reference point is the centre of the
// propeller plane, which faces the camera); the direction probabilities come from the angle of
// the leader's mount (two posts either side of the hull, above it, that turn with it: the line
// between them is perpendicular to the hull's axis, so it gives the heading directly; the hull's
// uniform white flank gives stereo too few points for its own principal axis), or, when both
// posts are not seen, from the cluster's horizontal orientation tensor; the covariance is the stereo error model (depth error
// z^2 sigma_d / (f B), lateral z sigma_px / f) plus a model term, both calibrated in fit().
//
// Image sizes: the rig's intrinsics describe the camera at one resolution. Images of another
// size with the same aspect ratio are accepted and the intrinsics scaled to them
// (PinholeIntrinsics::scaled_to); another aspect ratio (a crop, not a scaling) is rejected with
// a reason. Images wider than matching.max_working_width_px are downscaled before matching.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "trifuse/core/estimator.hpp"
#include "trifuse/core/estimator_registry.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/geometry/environment_map.hpp"

namespace trifuse::geometry {

/// Rectification and semi-global matching.
struct StereoMatchingOptions {
  double min_depth_m = 0.15;      ///< nearest depth searched: sets the disparity range
  double max_depth_m = 3.5;       ///< farther points are dropped
  int block_size_px = 5;          ///< SGBM matching block (odd)
  int uniqueness_ratio = 10;      ///< SGBM uniqueness margin [%]
  int speckle_window_px = 60;     ///< SGBM speckle filter window (0: off)
  int speckle_range_px = 2;       ///< SGBM speckle range
  int disp12_max_diff_px = 1;     ///< left-right consistency (-1: off)
  bool three_way = true;          ///< StereoSGBM::MODE_SGBM_3WAY (faster) instead of MODE_SGBM
  int max_working_width_px = 320; ///< wider images are downscaled to this width first (0: never)
  double min_texture = 2.5;       ///< pixels whose mean |horizontal gradient| over the block is below this (grey levels) get no disparity

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("min_depth_m", min_depth_m, "nearest depth searched [m] (sets the disparity range)");
    v("max_depth_m", max_depth_m, "points farther than this are dropped [m]");
    v("block_size_px", block_size_px, "SGBM block size (odd) [px]");
    v("uniqueness_ratio", uniqueness_ratio, "SGBM uniqueness ratio [%]");
    v("speckle_window_px", speckle_window_px, "SGBM speckle window (0 disables) [px]");
    v("speckle_range_px", speckle_range_px, "SGBM speckle range [px]");
    v("disp12_max_diff_px", disp12_max_diff_px, "SGBM left-right check (-1 disables) [px]");
    v("three_way", three_way, "use StereoSGBM::MODE_SGBM_3WAY");
    v("max_working_width_px", max_working_width_px, "downscale wider images to this width (0: never) [px]");
    v("min_texture", min_texture, "mean |d grey / du| over the block below which a disparity is dropped");
  }
};

/// Background subtraction and the crop of the cloud to where the leader can be.
struct StereoForegroundOptions {
  EnvironmentMapOptions environment;  ///< the pool the background is predicted from
  double margin_px = 2.5;             ///< a pixel is foreground when its disparity exceeds the background's by this
  double margin_fraction = 0.1;       ///< ... plus this fraction of the background disparity
  int ray_stride_px = 2;              ///< background rays cast every n-th pixel, disparity interpolated between
  double water_margin_m = 0.03;       ///< points closer than this to a wall, the floor or the surface are dropped
  double target_z_offset_m = 0.0;     ///< the leader's depth relative to the head's (paper: same depth)
  double band_below_m = 0.045;        ///< points lower than this below the leader's depth are dropped (frame crossbar)
  double band_above_m = 0.06;         ///< points higher than this above the leader's depth are dropped
  bool suppress_posts = false;        ///< drop band points in the columns of foreground above the hull (frame posts)
  double post_above_m = 0.075;        ///< foreground this far above the leader's depth is the frame's posts ...
  double post_du_px = 2.0;            ///< ... and band points within this many image columns of it
  double post_dd_px = 1.0;            ///< ... and this much disparity are the posts too: dropped

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("environment", environment, "the static scene (pool) the background is predicted from");
    v("margin_px", margin_px, "foreground: disparity above the background's by at least this [px]");
    v("margin_fraction", margin_fraction, "... plus this fraction of the background disparity");
    v("ray_stride_px", ray_stride_px, "background ray every n-th pixel, interpolated between [px]");
    v("water_margin_m", water_margin_m, "drop points within this of the floor, walls or surface [m]");
    v("target_z_offset_m", target_z_offset_m, "leader depth minus head depth [m]");
    v("band_below_m", band_below_m, "keep points at most this far below the leader's depth [m]");
    v("band_above_m", band_above_m, "keep points at most this far above the leader's depth [m]");
    v("suppress_posts", suppress_posts, "drop band points below foreground above the hull (the frame's posts)");
    v("post_above_m", post_above_m, "foreground this far above the leader's depth is a frame post [m]");
    v("post_du_px", post_du_px, "band points within this many columns of a post pixel ... [px]");
    v("post_dd_px", post_dd_px, "... and within this disparity of it are dropped [px]");
  }
};

/// The search for the leader's mount: two vertical posts either side of the hull that rise above
/// it and turn with it (their depth difference gives the heading; the hull's flank is too uniform
/// to match).
struct PostSearchOptions {
  double gap_m = 0.05;             ///< points closer than this across the line of sight are one post
  int min_points = 6;              ///< a post has at least this many points
  double min_separation_m = 0.15;  ///< the two posts are at least this far apart ...
  double max_separation_m = 0.5;   ///< ... and at most this far
  double max_offset_m = 0.35;      ///< each post lies within this of the hull cluster's centroid (horizontally)

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("gap_m", gap_m, "points closer than this across the line of sight are one post [m]");
    v("min_points", min_points, "a post has at least this many points");
    v("min_separation_m", min_separation_m, "the posts are at least this far apart [m]");
    v("max_separation_m", max_separation_m, "the posts are at most this far apart [m]");
    v("max_offset_m", max_offset_m, "each post lies within this of the hull cluster's centroid [m]");
  }
};

/// Point-cloud filtering, clustering and the choice of the target cluster.
struct StereoClusterOptions {
  double voxel_leaf_m = 0.01;            ///< voxel grid leaf
  int outlier_mean_k = 8;                ///< statistical outlier removal: neighbours
  double outlier_stddev_mult = 2.0;      ///< statistical outlier removal: threshold in SDs
  double cluster_tolerance_m = 0.025;    ///< Euclidean clustering distance at zero depth
  double tolerance_per_m2 = 0.01;        ///< tolerance grows by this times depth^2 (stereo depth noise)
  int min_cluster_points = 12;           ///< smaller clusters are noise
  double min_width_m = 0.04;             ///< a hull cluster is at least this wide (frame posts are 0.02 m)
  double max_width_m = 0.45;             ///< ... and at most this wide across the line of sight
  double min_height_m = 0.04;            ///< ... and at least this tall (streaks of mismatches are flat)
  /// ... and at most this share of its points beneath foreground above the hull: a cluster that
  /// is almost all the foot of something rising above the leader is a frame post, not the hull
  /// (the mount's posts flank the hull; 1 turns the test off)
  double max_under_post_share = 0.95;
  PostSearchOptions posts;               ///< the mount's posts, for the heading

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("voxel_leaf_m", voxel_leaf_m, "voxel grid leaf size [m]");
    v("outlier_mean_k", outlier_mean_k, "statistical outlier removal: neighbours");
    v("outlier_stddev_mult", outlier_stddev_mult, "statistical outlier removal: threshold [SD]");
    v("cluster_tolerance_m", cluster_tolerance_m, "Euclidean clustering tolerance at zero depth [m]");
    v("tolerance_per_m2", tolerance_per_m2, "clustering tolerance growth per depth^2 [1/m]");
    v("min_cluster_points", min_cluster_points, "clusters with fewer points are ignored");
    v("min_width_m", min_width_m, "narrower clusters (frame posts) are not the target [m]");
    v("max_width_m", max_width_m, "wider clusters are not the target [m]");
    v("min_height_m", min_height_m, "flatter clusters (mismatch streaks, the crossbar) are not the target [m]");
    v("max_under_post_share", max_under_post_share,
      "clusters with more of their points beneath foreground above the hull are frame posts (1: off)");
    v("posts", posts, "the search for the mount's two posts (heading)");
  }
};

/// The stereo error model and its calibration in fit().
struct StereoErrorModelOptions {
  double disparity_sigma_px = 0.3;  ///< sigma_d: depth sd = z^2 sigma_d / (f B) (prior until fit)
  double lateral_sigma_px = 1.5;    ///< sigma_px: lateral sd = z sigma_px / f (prior until fit)
  double model_sigma_m = 0.03;      ///< isotropic model term (target shape, offset) (prior until fit)
  bool calibrate = true;            ///< fit() re-estimates the three sigmas from the training split
  double coverage = 0.95;           ///< fit() scales the covariance so training coverage95 is this
  int fit_frame_stride = 3;         ///< fit() uses every n-th training frame (images are costly)
  double fit_gate_m = 0.35;         ///< fit() learns the model from clusters this close to the truth

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("disparity_sigma_px", disparity_sigma_px, "disparity error of the centroid [px]");
    v("lateral_sigma_px", lateral_sigma_px, "lateral image error of the centroid [px]");
    v("model_sigma_m", model_sigma_m, "isotropic model error [m]");
    v("calibrate", calibrate, "re-estimate the sigmas and offsets in fit()");
    v("coverage", coverage, "training coverage of the 95 % ellipse fit() aims for");
    v("fit_frame_stride", fit_frame_stride, "fit() uses every n-th training frame");
    v("fit_gate_m", fit_gate_m, "fit() learns from clusters within this of the truth (the leader, not clutter) [m]");
  }
};

/// What fit() learns: per action, the offset from the cluster's centroid to the reference point,
/// the class model of the shape features (horizontal anisotropy, lateral asymmetry), and the
/// error model's sigmas.
struct StereoCalibration {
  /// Reference point minus centroid, per action (L, S, R), in the camera's horizontal frame:
  /// (lateral x, depth z) [m], as offset = a + b * depth.
  std::array<Eigen::Vector2d, 3> offset_a_m;
  std::array<Eigen::Vector2d, 3> offset_b;
  /// Orientation features per action: mean and covariance (Gaussian class model).
  std::array<Eigen::Vector4d, 3> feature_mean;
  std::array<Eigen::Matrix4d, 3> feature_cov;
  /// The angle of the mount's post pair per action (robust mean and SD) [rad]: the direction
  /// model when both posts are seen (the shape features above otherwise).
  std::array<double, 3> post_angle_mean_rad{};
  std::array<double, 3> post_angle_sd_rad{};
  double post_outlier_share = 0.05;  ///< share of post angles no action explains (a wrong pair)
  double disparity_sigma_px = 0.3;
  double lateral_sigma_px = 1.5;
  double model_sigma_m = 0.03;
  double truncated_sigma_m = 0.1;  ///< extra isotropic term when the cluster touches an image border
  double scale = 1.0;  ///< covariance scale that gives the training coverage
  bool fitted = false;

  /// Uncalibrated defaults: no offset, features from the ideal shapes.
  static StereoCalibration defaults(const StereoErrorModelOptions& o);
  /// Every problem at once: finite values, positive sigmas and scale, SPD feature covariances.
  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("offset_a_m", offset_a_m, "per action (L, S, R): reference point minus centroid at zero depth (lateral, depth) [m]");
    v("offset_b", offset_b, "per action: growth of that offset per metre of depth");
    v("feature_mean", feature_mean, "per action: mean of the orientation features");
    v("feature_cov", feature_cov, "per action: covariance of the orientation features (rows)");
    v("post_angle_mean_rad", post_angle_mean_rad, "per action: angle of the mount's post pair [rad]");
    v("post_angle_sd_rad", post_angle_sd_rad, "per action: its SD [rad]");
    v("post_outlier_share", post_outlier_share, "share of post angles no action explains");
    v("disparity_sigma_px", disparity_sigma_px, "calibrated disparity error [px]");
    v("lateral_sigma_px", lateral_sigma_px, "calibrated lateral image error [px]");
    v("model_sigma_m", model_sigma_m, "calibrated isotropic model error [m]");
    v("truncated_sigma_m", truncated_sigma_m, "extra term for a cluster at an image border [m]");
    v("scale", scale, "covariance scale of the training coverage");
    v("fitted", fitted, "fit() found enough clusters to learn from");
  }
};

/// Everything stereo_triangulation reads from its config node.
struct StereoTriangulationOptions {
  StereoMatchingOptions matching;
  StereoForegroundOptions foreground;
  StereoClusterOptions cluster;
  StereoErrorModelOptions error_model;
  /// What fit() learned, as `trifuse fit` saves it (with error_model.calibrate: false); absent:
  /// the error model's priors until fit() runs.
  std::optional<StereoCalibration> calibration;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("matching", matching, "rectification and SGBM");
    v("foreground", foreground, "background subtraction and crop");
    v("cluster", cluster, "filtering, clustering, target choice");
    v("error_model", error_model, "stereo error model and its calibration");
    v("calibration", calibration, "what fit() learned (trifuse fit saves it); absent: the priors until fit()");
  }
};

class StereoPipeline;  // src/geometry/stereo_pipeline.hpp

/// The stereo estimator. Not thread-safe (it caches per image size); clone() per thread.
class StereoTriangulation : public Estimator {
 public:
  StereoTriangulation(std::string name, StereoTriangulationOptions options, const SensorRig& rig);
  ~StereoTriangulation() override;
  StereoTriangulation(const StereoTriangulation& other);
  StereoTriangulation& operator=(const StereoTriangulation&) = delete;

  std::string name() const override { return name_; }
  Modalities required() const override { return Modality::kCamera; }
  void fit(const LabelledSource& train) override;
  std::unique_ptr<Estimator> clone() const override;
  /// The options with the calibration in place and error_model.calibrate: false.
  YAML::Node fitted_config(const std::string& dir) const override;

  const StereoTriangulationOptions& options() const { return options_; }
  const StereoCalibration& calibration() const { return calibration_; }

 protected:
  Estimate estimate_impl(const Observation& obs) override;

 private:
  std::string name_;
  StereoTriangulationOptions options_;
  SensorRig rig_;
  std::unique_ptr<StereoPipeline> pipeline_;
  StereoCalibration calibration_;
};

/// Registers `stereo_triangulation`.
void register_stereo_triangulation(EstimatorRegistry& registry);

}  // namespace trifuse::geometry
