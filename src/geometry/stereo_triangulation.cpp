#include "trifuse/geometry/stereo_triangulation.hpp"

#include <cmath>
#include <utility>

#include <Eigen/Eigenvalues>

#include "stereo_calibration.hpp"
#include "stereo_pipeline.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse::geometry {

std::vector<Problem> StereoMatchingOptions::validate() const {
  Problems p;
  p.require(min_depth_m > 0, "min_depth_m", "must be > 0 (got " + format_number(min_depth_m) + ")");
  p.require(max_depth_m > min_depth_m, "max_depth_m",
            "must be > min_depth_m (got " + format_number(max_depth_m) + ")");
  p.require(block_size_px >= 1 && block_size_px <= 21 && block_size_px % 2 == 1, "block_size_px",
            "must be odd in [1, 21] (got " + std::to_string(block_size_px) + ")");
  p.require(uniqueness_ratio >= 0 && uniqueness_ratio <= 100, "uniqueness_ratio",
            "must be in [0, 100] (got " + std::to_string(uniqueness_ratio) + ")");
  p.require(speckle_window_px >= 0, "speckle_window_px", "must be >= 0 (got " + std::to_string(speckle_window_px) + ")");
  p.require(speckle_range_px >= 0, "speckle_range_px", "must be >= 0 (got " + std::to_string(speckle_range_px) + ")");
  p.require(disp12_max_diff_px >= -1, "disp12_max_diff_px",
            "must be >= -1 (got " + std::to_string(disp12_max_diff_px) + ")");
  p.require(min_texture >= 0, "min_texture", "must be >= 0 (got " + format_number(min_texture) + ")");
  p.require(max_working_width_px == 0 || max_working_width_px >= 64, "max_working_width_px",
            "must be 0 or >= 64 (got " + std::to_string(max_working_width_px) + ")");
  return p.take();
}

std::vector<Problem> StereoForegroundOptions::validate() const {
  Problems p;
  p.nested("environment", environment.validate());
  p.require(margin_px >= 0, "margin_px", "must be >= 0 (got " + format_number(margin_px) + ")");
  p.require(margin_fraction >= 0 && margin_fraction < 1, "margin_fraction",
            "must be in [0, 1) (got " + format_number(margin_fraction) + ")");
  p.require(ray_stride_px >= 1 && ray_stride_px <= 16, "ray_stride_px",
            "must be in [1, 16] (got " + std::to_string(ray_stride_px) + ")");
  p.require(water_margin_m >= 0, "water_margin_m", "must be >= 0 (got " + format_number(water_margin_m) + ")");
  p.require(std::isfinite(target_z_offset_m), "target_z_offset_m", "must be finite");
  p.require(band_below_m > 0, "band_below_m", "must be > 0 (got " + format_number(band_below_m) + ")");
  p.require(band_above_m > 0, "band_above_m", "must be > 0 (got " + format_number(band_above_m) + ")");
  p.require(post_above_m >= band_above_m, "post_above_m",
            "must be >= band_above_m (got " + format_number(post_above_m) + ")");
  p.require(post_du_px >= 0, "post_du_px", "must be >= 0 (got " + format_number(post_du_px) + ")");
  p.require(post_dd_px >= 0, "post_dd_px", "must be >= 0 (got " + format_number(post_dd_px) + ")");
  return p.take();
}

std::vector<Problem> PostSearchOptions::validate() const {
  Problems p;
  p.require(gap_m > 0, "gap_m", "must be > 0 (got " + format_number(gap_m) + ")");
  p.require(min_points >= 2, "min_points", "must be >= 2 (got " + std::to_string(min_points) + ")");
  p.require(min_separation_m > 0, "min_separation_m", "must be > 0 (got " + format_number(min_separation_m) + ")");
  p.require(max_separation_m > min_separation_m, "max_separation_m",
            "must be > min_separation_m (got " + format_number(max_separation_m) + ")");
  p.require(max_offset_m > 0, "max_offset_m", "must be > 0 (got " + format_number(max_offset_m) + ")");
  return p.take();
}

std::vector<Problem> StereoClusterOptions::validate() const {
  Problems p;
  p.nested("posts", posts.validate());
  p.require(voxel_leaf_m >= 0.001 && voxel_leaf_m <= 0.2, "voxel_leaf_m",
            "must be in [0.001, 0.2] m (got " + format_number(voxel_leaf_m) + ")");
  p.require(outlier_mean_k >= 2, "outlier_mean_k", "must be >= 2 (got " + std::to_string(outlier_mean_k) + ")");
  p.require(outlier_stddev_mult > 0, "outlier_stddev_mult",
            "must be > 0 (got " + format_number(outlier_stddev_mult) + ")");
  p.require(cluster_tolerance_m > 0, "cluster_tolerance_m",
            "must be > 0 (got " + format_number(cluster_tolerance_m) + ")");
  p.require(tolerance_per_m2 >= 0, "tolerance_per_m2", "must be >= 0 (got " + format_number(tolerance_per_m2) + ")");
  p.require(min_cluster_points >= 3, "min_cluster_points",
            "must be >= 3 (got " + std::to_string(min_cluster_points) + ")");
  p.require(min_width_m >= 0, "min_width_m", "must be >= 0 (got " + format_number(min_width_m) + ")");
  p.require(min_height_m >= 0, "min_height_m", "must be >= 0 (got " + format_number(min_height_m) + ")");
  p.require(max_width_m > min_width_m, "max_width_m", "must be > min_width_m (got " + format_number(max_width_m) + ")");
  p.require(max_under_post_share > 0 && max_under_post_share <= 1, "max_under_post_share",
            "must be in (0, 1] (got " + format_number(max_under_post_share) + ")");
  return p.take();
}

std::vector<Problem> StereoErrorModelOptions::validate() const {
  Problems p;
  p.require(disparity_sigma_px > 0, "disparity_sigma_px",
            "must be > 0 (got " + format_number(disparity_sigma_px) + ")");
  p.require(lateral_sigma_px > 0, "lateral_sigma_px", "must be > 0 (got " + format_number(lateral_sigma_px) + ")");
  p.require(model_sigma_m > 0, "model_sigma_m", "must be > 0 (got " + format_number(model_sigma_m) + ")");
  p.require(coverage > 0.5 && coverage < 1.0, "coverage", "must be in (0.5, 1) (got " + format_number(coverage) + ")");
  p.require(fit_gate_m > 0, "fit_gate_m", "must be > 0 (got " + format_number(fit_gate_m) + ")");
  p.require(fit_frame_stride >= 1, "fit_frame_stride", "must be >= 1 (got " + std::to_string(fit_frame_stride) + ")");
  return p.take();
}

std::vector<Problem> StereoTriangulationOptions::validate() const {
  Problems p;
  p.nested("matching", matching.validate());
  p.nested("foreground", foreground.validate());
  p.nested("cluster", cluster.validate());
  p.nested("error_model", error_model.validate());
  if (calibration) p.nested("calibration", calibration->validate());
  return p.take();
}

std::vector<Problem> StereoCalibration::validate() const {
  Problems p;
  for (int k = 0; k < 3; ++k) {
    const std::string i = "[" + std::to_string(k) + "]";
    p.require(offset_a_m[k].allFinite(), "offset_a_m" + i, "must be finite");
    p.require(offset_b[k].allFinite(), "offset_b" + i, "must be finite");
    p.require(feature_mean[k].allFinite(), "feature_mean" + i, "must be finite");
    const Eigen::Matrix4d& c = feature_cov[k];
    const bool spd = c.allFinite() && (c - c.transpose()).norm() <= 1e-9 * (1.0 + c.norm()) &&
                     Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(c).eigenvalues().minCoeff() > 0;
    p.require(spd, "feature_cov" + i, "must be a finite symmetric positive-definite 4x4 matrix");
    p.require(std::isfinite(post_angle_mean_rad[k]), "post_angle_mean_rad" + i, "must be finite");
    p.require(std::isfinite(post_angle_sd_rad[k]) && post_angle_sd_rad[k] > 0, "post_angle_sd_rad" + i, "must be > 0");
  }
  p.require(std::isfinite(post_outlier_share) && post_outlier_share >= 0 && post_outlier_share < 1, "post_outlier_share",
            "must be in [0, 1)");
  for (const auto& [key, value] : {std::pair<const char*, double>{"disparity_sigma_px", disparity_sigma_px},
                                   {"lateral_sigma_px", lateral_sigma_px},
                                   {"model_sigma_m", model_sigma_m},
                                   {"truncated_sigma_m", truncated_sigma_m},
                                   {"scale", scale}})
    p.require(std::isfinite(value) && value > 0, key, "must be > 0 (got " + format_number(value) + ")");
  return p.take();
}

StereoTriangulation::StereoTriangulation(std::string name, StereoTriangulationOptions options, const SensorRig& rig)
    : name_(std::move(name)),
      options_(std::move(options)),
      rig_(rig),
      pipeline_(std::make_unique<StereoPipeline>(rig_, options_)),
      calibration_(options_.calibration ? *options_.calibration : StereoCalibration::defaults(options_.error_model)) {
  options_.calibration.reset();  // calibration_ holds it; fitted_config() writes it back
}

YAML::Node StereoTriangulation::fitted_config(const std::string& /*dir*/) const {
  StereoTriangulationOptions o = options_;
  o.error_model.calibrate = false;
  o.calibration = calibration_;
  return estimator_config("stereo_triangulation", name_, config::to_yaml(o));
}

StereoTriangulation::~StereoTriangulation() = default;

StereoTriangulation::StereoTriangulation(const StereoTriangulation& o)
    : Estimator(o),
      name_(o.name_),
      options_(o.options_),
      rig_(o.rig_),
      pipeline_(std::make_unique<StereoPipeline>(*o.pipeline_)),
      calibration_(o.calibration_) {}

std::unique_ptr<Estimator> StereoTriangulation::clone() const { return std::make_unique<StereoTriangulation>(*this); }

Estimate StereoTriangulation::estimate_impl(const Observation& obs) {
  if (!obs.stereo) return Estimate::invalid("no stereo pair", InvalidReason::kMissingModality);
  const std::string bad = check_stereo_images(*obs.stereo, rig_.camera.intrinsics);
  if (!bad.empty()) return Estimate::invalid(bad, InvalidReason::kBadInput);
  PipelineResult r = pipeline_->run(*obs.stereo);
  if (!r.cluster) return Estimate::invalid(r.reason);
  Estimate e = estimate_from_cluster(*r.cluster, calibration_);
  e.timings.stages_ms = std::move(r.stages_ms);
  return e;
}

void StereoTriangulation::fit(const LabelledSource& train) {
  if (!options_.error_model.calibrate) return;
  std::vector<CalibrationSample> samples;
  std::size_t index = 0;
  const auto stride = static_cast<std::size_t>(options_.error_model.fit_frame_stride);
  train.for_each([&](const Observation& obs, const GroundTruth& truth) {
    if (index++ % stride != 0 || !obs.stereo) return;
    if (!check_stereo_images(*obs.stereo, rig_.camera.intrinsics).empty()) return;
    PipelineResult r = pipeline_->run(*obs.stereo);
    if (r.cluster) samples.push_back({*r.cluster, truth});
  });
  calibration_ = calibrate_stereo(samples, options_.error_model);
}

void register_stereo_triangulation(EstimatorRegistry& registry) {
  registry.add("stereo_triangulation",
               "stereo pair: SGBM disparity, background subtraction against the pool map, PCL clustering; "
               "position from the target cluster's centroid, direction from its principal axis",
               [](const EstimatorSpec& spec) -> std::unique_ptr<Estimator> {
                 if (spec.rig == nullptr) throw ConfigError(std::vector<std::string>{"stereo_triangulation needs a sensor rig"});
                 auto options = config::load<StereoTriangulationOptions>(spec.options, spec.source, spec.path);
                 return std::make_unique<StereoTriangulation>(spec.name, std::move(options), *spec.rig);
               },
               [] { return config::to_yaml(StereoTriangulationOptions{}); });
}

}  // namespace trifuse::geometry
