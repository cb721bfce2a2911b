#include "trifuse/sim/camera_model.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "camera_render.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse::sim {

namespace {
bool in01(double v) { return v >= 0 && v <= 1; }
bool rgb01(const Eigen::Vector3d& c) { return c.minCoeff() >= 0 && c.maxCoeff() <= 1; }
}  // namespace

std::vector<Problem> CameraSimOptions::validate() const {
  Problems p;
  p.require(width_px >= 8 && width_px <= 8192, "width_px", "must be in [8, 8192] (got " + std::to_string(width_px) + ")");
  p.require(height_px >= 8 && height_px <= 8192, "height_px", "must be in [8, 8192] (got " + std::to_string(height_px) + ")");
  p.require(exposure > 0, "exposure", "must be > 0 (got " + format_number(exposure) + ")");
  p.require(exposure_time_s >= 0 && exposure_time_s < 1, "exposure_time_s", "must be in [0, 1) s (got " + format_number(exposure_time_s) + ")");
  p.require(illumination > 0, "illumination", "must be > 0 (got " + format_number(illumination) + ")");
  p.require(downwelling_k_factor >= 0, "downwelling_k_factor", "must be >= 0 (got " + format_number(downwelling_k_factor) + ")");
  p.require(in01(ambient_fraction), "ambient_fraction", "must be in [0, 1] (got " + format_number(ambient_fraction) + ")");
  p.require(light_zenith_deg >= 0 && light_zenith_deg < 90, "light_zenith_deg", "must be in [0, 90) (got " + format_number(light_zenith_deg) + ")");
  p.require(std::isfinite(light_azimuth_deg), "light_azimuth_deg", "must be finite");
  p.require(sky_radiance >= 0, "sky_radiance", "must be >= 0 (got " + format_number(sky_radiance) + ")");
  p.require(tile_size_m > 0, "tile_size_m", "must be > 0 (got " + format_number(tile_size_m) + ")");
  p.require(grout_width_m >= 0 && grout_width_m < tile_size_m, "grout_width_m", "must be in [0, tile_size_m) (got " + format_number(grout_width_m) + ")");
  p.require(rgb01(tile_rgb), "tile_rgb", "each channel must be in [0, 1]");
  p.require(rgb01(grout_rgb), "grout_rgb", "each channel must be in [0, 1]");
  p.require(tile_variation >= 0 && tile_variation < 1, "tile_variation", "must be in [0, 1) (got " + format_number(tile_variation) + ")");
  p.require(caustic_wavelength_m > 0, "caustic_wavelength_m", "must be > 0 (got " + format_number(caustic_wavelength_m) + ")");
  p.require(caustic_slope_rms >= 0 && caustic_slope_rms < 0.5, "caustic_slope_rms", "must be in [0, 0.5) (got " + format_number(caustic_slope_rms) + ")");
  p.require(caustic_waves >= 1 && caustic_waves <= 64, "caustic_waves", "must be in [1, 64] (got " + std::to_string(caustic_waves) + ")");
  p.require(caustic_speed_factor >= 0, "caustic_speed_factor", "must be >= 0 (got " + format_number(caustic_speed_factor) + ")");
  p.require(caustic_texel_m > 0 && caustic_texel_m <= 0.5 * caustic_wavelength_m, "caustic_texel_m",
            "must be in (0, caustic_wavelength_m / 2] (got " + format_number(caustic_texel_m) + ")");
  p.require(caustic_max_gain >= 1, "caustic_max_gain", "must be >= 1 (got " + format_number(caustic_max_gain) + ")");
  p.require(rgb01(hull_rgb), "hull_rgb", "each channel must be in [0, 1]");
  p.require(rgb01(thruster_rgb), "thruster_rgb", "each channel must be in [0, 1]");
  p.require(rgb01(propeller_rgb), "propeller_rgb", "each channel must be in [0, 1]");
  p.require(rgb01(frame_rgb), "frame_rgb", "each channel must be in [0, 1]");
  p.require(frame_specular >= 0, "frame_specular", "must be >= 0 (got " + format_number(frame_specular) + ")");
  p.require(frame_shininess >= 1, "frame_shininess", "must be >= 1 (got " + format_number(frame_shininess) + ")");
  p.require(propeller_blades >= 1 && propeller_blades <= 12, "propeller_blades", "must be in [1, 12] (got " + std::to_string(propeller_blades) + ")");
  p.require(blade_fraction > 0 && blade_fraction <= 1, "blade_fraction", "must be in (0, 1] (got " + format_number(blade_fraction) + ")");
  p.require(jet_particles_full_thrust >= 0, "jet_particles_full_thrust", "must be >= 0 (got " + std::to_string(jet_particles_full_thrust) + ")");
  p.require(jet_reference_thrust_n > 0, "jet_reference_thrust_n", "must be > 0 (got " + format_number(jet_reference_thrust_n) + ")");
  p.require(jet_particle_diameter_m > 0, "jet_particle_diameter_m", "must be > 0 (got " + format_number(jet_particle_diameter_m) + ")");
  p.require(jet_length_m > 0, "jet_length_m", "must be > 0 (got " + format_number(jet_length_m) + ")");
  p.require(jet_spread >= 0, "jet_spread", "must be >= 0 (got " + format_number(jet_spread) + ")");
  p.require(in01(bubble_fraction), "bubble_fraction", "must be in [0, 1] (got " + format_number(bubble_fraction) + ")");
  p.require(snow_diameter_m > 0, "snow_diameter_m", "must be > 0 (got " + format_number(snow_diameter_m) + ")");
  p.require(snow_max_range_m > 0 && snow_max_range_m <= 10, "snow_max_range_m", "must be in (0, 10] m (got " + format_number(snow_max_range_m) + ")");
  p.require(in01(snow_albedo), "snow_albedo", "must be in [0, 1] (got " + format_number(snow_albedo) + ")");
  p.require(shift_limit_m >= 0, "shift_limit_m", "must be >= 0 (got " + format_number(shift_limit_m) + ")");
  p.require(read_noise_sigma >= 0 && read_noise_sigma < 0.5, "read_noise_sigma", "must be in [0, 0.5) (got " + format_number(read_noise_sigma) + ")");
  p.require(shot_noise_sigma_full_scale >= 0 && shot_noise_sigma_full_scale < 0.5, "shot_noise_sigma_full_scale",
            "must be in [0, 0.5) (got " + format_number(shot_noise_sigma_full_scale) + ")");
  p.require(vignetting >= 0 && vignetting < 1, "vignetting", "must be in [0, 1) (got " + format_number(vignetting) + ")");
  p.require(gamma >= 1 && gamma <= 3, "gamma", "must be in [1, 3] (got " + format_number(gamma) + ")");
  p.require(forward_scatter_reference_width_px > 0, "forward_scatter_reference_width_px",
            "must be > 0 (got " + format_number(forward_scatter_reference_width_px) + ")");
  return p.take();
}

double target_contrast(const cv::Mat& bgr, const cv::Mat& mask, int ring_px, double* background_rms) {
  if (background_rms) *background_rms = 0.0;
  if (bgr.empty() || mask.empty() || cv::countNonZero(mask) == 0) return 0.0;
  cv::Mat inner, outer;
  const auto disc = [](int r) { return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)); };
  cv::dilate(mask, inner, disc(2));
  cv::dilate(mask, outer, disc(std::max(3, ring_px)));
  double sum_bg = 0, sum_bg2 = 0;
  std::size_t n_bg = 0;
  std::vector<double> target_y;
  for (int v = 0; v < bgr.rows; ++v) {
    const auto* px = bgr.ptr<cv::Vec3b>(v);
    const auto* m = mask.ptr<std::uint8_t>(v);
    const auto* mi = inner.ptr<std::uint8_t>(v);
    const auto* mo = outer.ptr<std::uint8_t>(v);
    for (int u = 0; u < bgr.cols; ++u) {
      const double y = (0.114 * px[u][0] + 0.587 * px[u][1] + 0.299 * px[u][2]) / 255.0;
      if (m[u]) {
        target_y.push_back(y);
      } else if (mo[u] && !mi[u]) {
        sum_bg += y;
        sum_bg2 += y * y;
        ++n_bg;
      }
    }
  }
  if (n_bg == 0) return 0.0;
  const double mean_bg = std::max(sum_bg / n_bg, 1.0 / 255.0);
  if (background_rms) *background_rms = std::sqrt(std::max(0.0, sum_bg2 / n_bg - (sum_bg / n_bg) * (sum_bg / n_bg))) / mean_bg;
  double s2 = 0;
  for (double y : target_y) s2 += (y - mean_bg) * (y - mean_bg);
  return std::sqrt(s2 / target_y.size()) / mean_bg;
}

// One frame: the stages of camera_render.hpp, in order.
StereoImages StereoCameraModel::Impl::render(const Scene& scene, const Eigen::Isometry3d& T_world_head, double t_s,
                                             const std::array<ThrusterState, 2>& thrusters, Rng& rng,
                                             CameraTruth* truth) {
  const PoolGeometry& pool = scene.pool();
  if (!caustics) {
    Rng rc(seed ^ 0xca05711cull);
    caustics = std::make_unique<CausticMap>(pool.size_x_m, pool.size_y_m, opt.caustic_texel_m, opt.caustic_wavelength_m,
                                            opt.caustic_slope_rms, opt.caustic_waves, opt.caustic_speed_factor, rc);
  }
  caustics->update(t_s);

  // --- per-frame random draws, in a fixed order ---
  // Three normals are skipped: they drew the camera's own target vibration, which no other
  // sensor saw (removed: the leader's vibration is LeaderMotion's, in scene.pose()). Skipping
  // them keeps the noise seed, and so every simulated dataset's bytes, as they were.
  for (int k = 0; k < 3; ++k) rng.normal();
  const std::uint64_t noise_seed = rng.next_u64();

  update_backgrounds(scene, T_world_head);
  bool recast = true;
  const Eigen::Vector3d delta = update_target(scene, T_world_head, recast);  // displacement of the cached layer

  Frame f;
  for (int k = 0; k < 2; ++k) {
    compose_background(k, f);
    if (eyes[k].roi.area() == 0) continue;
    build_target_layer(k, thrusters, t_s);
    paste_target_layer(scene, k, delta, f);
  }
  render_particles(scene, draw_particles(scene, T_world_head, thrusters, rng), f);
  forward_scatter(f);
  motion_blur(T_world_head, t_s, f);
  const StereoImages out = sensor(noise_seed, f);
  if (truth) fill_truth(scene, f, out, recast, *truth);
  return out;
}

StereoCameraModel::StereoCameraModel(const CameraSimOptions& options, const Water& water, const StereoCamera& rig_camera,
                                     std::uint64_t case_seed)
    : impl_(std::make_unique<Impl>(options, water, rig_camera, case_seed)) {}

StereoCameraModel::~StereoCameraModel() = default;

StereoImages StereoCameraModel::render(const Scene& scene, const Eigen::Isometry3d& T_world_head, double t_s,
                                       const std::array<ThrusterState, 2>& thrusters, Rng& rng, CameraTruth* truth) {
  return impl_->render(scene, T_world_head, t_s, thrusters, rng, truth);
}

const PinholeIntrinsics& StereoCameraModel::intrinsics() const { return impl_->K; }

std::vector<std::string> write_sample_images(const std::string& dir, int width_px, int height_px, std::uint64_t seed) {
  std::filesystem::create_directories(dir);
  const SensorRig rig = SensorRig::paper_default();
  const Propulsion propulsion;
  const auto thrusters = propulsion.thrusters(Direction::kStraight);
  CameraSimOptions opt;
  opt.width_px = width_px;
  opt.height_px = height_px;
  struct Sample {
    const char* name;
    double x, y;
    bool river;
  };
  const Sample samples[] = {
      {"camera_pool_x100_y090", 1.0, 0.9, false}, {"camera_pool_x100_y190", 1.0, 1.9, false},
      {"camera_pool_x100_y290", 1.0, 2.9, false}, {"camera_pool_x060_y090", 0.6, 0.9, false},
      {"camera_pool_x060_y190", 0.6, 1.9, false}, {"camera_pool_x060_y290", 0.6, 2.9, false},
      {"camera_river_x100_y090", 1.0, 0.9, true}, {"camera_river_x100_y190", 1.0, 1.9, true},
  };
  std::vector<std::string> written;
  for (const auto& s : samples) {
    TargetPose pose;
    pose.x_m = s.x;
    pose.y_m = s.y;
    const Scene scene(PoolGeometry{}, TargetGeometry{}, pose);
    StereoCameraModel model(opt, s.river ? Water::river() : Water::pool(), rig.camera, seed);
    Rng rng(seed);
    const StereoImages im = model.render(scene, rig.T_world_head_iso(), 30.0, thrusters, rng);
    const std::string path = (std::filesystem::path(dir) / (std::string(s.name) + ".png")).string();
    const std::string tmp = path + ".tmp.png";
    if (!cv::imwrite(tmp, im.left)) throw DataError("could not write sample image " + tmp);
    std::filesystem::rename(tmp, path);
    written.push_back(path);
  }
  return written;
}

}  // namespace trifuse::sim

