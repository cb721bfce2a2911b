#include "trifuse/sim/camera_model.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "trifuse/core/error.hpp"
#include "trifuse/sim/caustic_map.hpp"
#include "trifuse/sim/pool_texture.hpp"

namespace trifuse::sim {

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr double kWaterIndex = 1.333;
constexpr float kInf = std::numeric_limits<float>::infinity();

bool in01(double v) { return v >= 0 && v <= 1; }
bool rgb01(const Eigen::Vector3d& c) { return c.minCoeff() >= 0 && c.maxCoeff() <= 1; }

// Integral over [0, u] of a periodic pulse of width g per period P (pulse on [0, g)).
double pulse_integral(double u, double period, double g) {
  const double n = std::floor(u / period);
  return n * g + std::clamp(u - n * period, 0.0, g);
}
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

// ---------------------------------------------------------------------------------------------

struct StereoCameraModel::Impl {
  CameraSimOptions opt;
  Water water;
  StereoCamera rig;
  PinholeIntrinsics K;
  int W, H;
  std::uint64_t seed;
  PoolTexture texture;
  std::unique_ptr<CausticMap> caustics;  // built on first render (needs the pool size)
  Eigen::Vector3d light_dir;             // unit, toward the light, in water
  std::vector<float> ray_opt;            // 3 per pixel, unit direction in the optical frame
  std::vector<float> range_mult;         // per pixel multiplier on the range (non-uniform water)
  std::vector<float> vignette;           // per pixel

  struct Eye {
    Eigen::Isometry3d T_world_opt;
    // Background (pool only), valid for bg_head.
    bool bg_valid = false;
    Eigen::Matrix4d bg_head;
    std::vector<float> bg_t;        // first-hit range [m]
    std::vector<float> bg_direct;   // 3 per pixel: attenuated direct light (caustics modulate it)
    std::vector<float> bg_rest;     // 3 per pixel: attenuated ambient light + backscatter
    std::vector<float> bg_caustic;  // 3 per pixel: x, y, depth of the lit point; depth < 0: none
    std::vector<std::uint32_t> cz_pixel;     // pixels whose direct light the caustics modulate
    std::vector<CausticMap::Sample> cz_at;   // and where on the caustic map they are
    // Per-frame work buffers (reused).
    cv::Mat img, depth, noise, layer, lrange;
    std::vector<float> bg_zeff;     // effective range for forward scatter
    // Target layer in a region of interest.
    cv::Rect roi;
    std::vector<std::uint8_t> tg_hit;
    std::vector<float> tg_t, tg_col, tg_behind, tg_theta, tg_rho, tg_zeff;
    std::vector<std::int8_t> tg_prop;
  };
  std::array<Eye, 2> eyes;

  // Target cache reference.
  bool tg_valid = false;
  Eigen::Matrix3d tg_head_R;
  Eigen::Vector3d tg_head_t, tg_origin;
  double tg_heading = 0;
  TargetGeometry tg_geom;
  // For camera-motion blur.
  bool have_prev = false;
  double prev_t = 0;
  Eigen::Vector3d prev_head_t;

  Impl(const CameraSimOptions& o, const Water& w, const StereoCamera& r, std::uint64_t s)
      : opt(o), water(w), rig(r), seed(s),
        texture(PoolTextureParams{o.tile_size_m, o.grout_width_m, o.tile_rgb, o.grout_rgb, o.tile_variation},
                s ^ 0x7e57u) {
    Problems p;
    p.nested("camera_sim", opt.validate());
    p.nested("water", water.validate());
    p.nested("camera", rig.validate());
    if (!p.list().empty()) {
      std::vector<std::string> lines;
      for (const auto& q : p.list()) lines.push_back(q.to_string());
      throw ConfigError(lines);
    }
    K = rig.intrinsics.scaled_to(opt.width_px, opt.height_px);
    W = K.width_px;
    H = K.height_px;
    const double zen_w = std::asin(std::sin(opt.light_zenith_deg * kDeg) / kWaterIndex);
    const double az = opt.light_azimuth_deg * kDeg;
    light_dir = Eigen::Vector3d(std::sin(zen_w) * std::cos(az), std::sin(zen_w) * std::sin(az), std::cos(zen_w));
    const std::size_t N = static_cast<std::size_t>(W) * H;
    ray_opt.resize(3 * N);
    vignette.resize(N);
    const double rc2 = (0.25 * W * W + 0.25 * H * H);
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const Eigen::Vector3d d = unproject(u, v);
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        for (int c = 0; c < 3; ++c) ray_opt[3 * i + c] = static_cast<float>(d[c]);
        const double du = u - 0.5 * (W - 1), dv = v - 0.5 * (H - 1);
        vignette[i] = static_cast<float>(1.0 - opt.vignetting * (du * du + dv * dv) / rc2);
      }
    // Non-uniform water: a smooth random multiplier on the range, fixed for the case.
    Rng r_field(seed ^ 0x5eed0f1e1dull);
    cv::Mat coarse(4, 5, CV_32F);
    for (int j = 0; j < coarse.rows; ++j)
      for (int i = 0; i < coarse.cols; ++i)
        coarse.at<float>(j, i) = static_cast<float>(r_field.uniform(water.range_multiplier_min, water.range_multiplier_max));
    cv::Mat fine;
    cv::resize(coarse, fine, cv::Size(W, H), 0, 0, cv::INTER_CUBIC);
    range_mult.resize(N);
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u)
        range_mult[static_cast<std::size_t>(v) * W + u] = std::clamp(
            fine.at<float>(v, u), static_cast<float>(water.range_multiplier_min), static_cast<float>(water.range_multiplier_max));
    eyes[0].T_world_opt.setIdentity();
    eyes[1].T_world_opt.setIdentity();
  }

  // Unit ray in the optical frame through pixel (u, v), distortion inverted by fixed-point iteration.
  Eigen::Vector3d unproject(double u, double v) const {
    const double x0 = (u - K.cx_px) / K.fx_px, y0 = (v - K.cy_px) / K.fy_px;
    const auto& d = K.distortion;
    double x = x0, y = y0;
    if (d.cwiseAbs().maxCoeff() > 0) {
      for (int it = 0; it < 10; ++it) {
        const double r2 = x * x + y * y;
        const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
        const double dx = 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
        const double dy = d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
        x = (x0 - dx) / radial;
        y = (y0 - dy) / radial;
      }
    }
    return Eigen::Vector3d(x, y, 1.0).normalized();
  }

  // Pixel coordinates of a point in the optical frame (Z > 0).
  Eigen::Vector2d project(const Eigen::Vector3d& X) const {
    double x = X.x() / X.z(), y = X.y() / X.z();
    const auto& d = K.distortion;
    const double r2 = x * x + y * y;
    const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
    const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
    const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
    return Eigen::Vector2d(K.fx_px * xd + K.cx_px, K.fy_px * yd + K.cy_px);
  }

  Eigen::Vector3d ray_world(const Eye& e, std::size_t i) const {
    return e.T_world_opt.linear() * Eigen::Vector3d(ray_opt[3 * i], ray_opt[3 * i + 1], ray_opt[3 * i + 2]);
  }

  double cam_depth(const PoolGeometry& pool) const {
    return pool.water_depth_m - 0.5 * (eyes[0].T_world_opt.translation().z() + eyes[1].T_world_opt.translation().z());
  }

  // Light reaching a surface element: ambient and direct parts, per channel, before the water
  // path to the camera. E(depth) = illumination * exp(-K_d (depth - camera depth)).
  void shade(const Eigen::Vector3d& albedo, const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
             const Eigen::Vector3d& view_dir, double water_depth, double depth_cam, double specular, double shininess,
             Eigen::Vector3d& ambient, Eigen::Vector3d& direct) const {
    const double depth = water_depth - point.z();
    Eigen::Vector3d E;
    for (int c = 0; c < 3; ++c)
      E[c] = opt.illumination * std::exp(-opt.downwelling_k_factor * water.beta_d_per_m[c] * (depth - depth_cam));
    const double a = opt.ambient_fraction;
    const double nl = std::max(0.0, normal.dot(light_dir));
    ambient = albedo.cwiseProduct(E) * (a * 0.5 * (1.0 + normal.z()));
    direct = albedo.cwiseProduct(E) * ((1.0 - a) * nl / light_dir.z());
    if (specular > 0 && nl > 0) {
      const Eigen::Vector3d h = (light_dir - view_dir).normalized();
      direct += E * ((1.0 - a) * specular * std::pow(std::max(0.0, normal.dot(h)), shininess));
    }
  }

  // Attenuation along the water path (Akkaynak-Treibitz revised model).
  void water_path(double z_eff, Eigen::Vector3d& att, Eigen::Vector3d& backscatter) const {
    for (int c = 0; c < 3; ++c) {
      att[c] = std::exp(-water.beta_d_per_m[c] * z_eff);
      backscatter[c] = water.b_inf_rgb[c] * (1.0 - std::exp(-water.beta_b_per_m[c] * z_eff));
    }
  }

  void build_background(const Scene& scene, Eye& e) {
    const std::size_t N = static_cast<std::size_t>(W) * H;
    e.bg_t.assign(N, kInf);
    e.bg_direct.assign(3 * N, 0.f);
    e.bg_rest.assign(3 * N, 0.f);
    e.bg_caustic.assign(3 * N, -1.f);
    e.bg_zeff.assign(N, 0.f);
    const PoolGeometry& pool = scene.pool();
    const double dcam = cam_depth(pool);
    const Eigen::Vector3d o = e.T_world_opt.translation();
    const double pixel_angle = 1.0 / K.fx_px;
    const double sin_crit = 1.0 / kWaterIndex;
    const double r0 = std::pow((kWaterIndex - 1.0) / (kWaterIndex + 1.0), 2);
    for (std::size_t i = 0; i < N; ++i) {
      const Eigen::Vector3d d = ray_world(e, i);
      const Hit h = scene.intersect_pool(Ray{o, d});
      if (!h.hit()) continue;
      e.bg_t[i] = static_cast<float>(h.t);
      Eigen::Vector3d amb = Eigen::Vector3d::Zero(), dir = Eigen::Vector3d::Zero();
      double z_total = h.t;
      Eigen::Vector3d lit_point = h.point;
      bool caustic = false;
      if (h.material == Material::kSurface) {
        const double cos_i = std::abs(d.z());
        const double sin_i = std::sqrt(std::max(0.0, 1.0 - cos_i * cos_i));
        if (sin_i < sin_crit) {
          // Snell's window: the sky, less the Fresnel reflection (Schlick, on the air side).
          const double sin_t = sin_i * kWaterIndex;
          const double cos_t = std::sqrt(std::max(0.0, 1.0 - sin_t * sin_t));
          const double R = r0 + (1 - r0) * std::pow(1 - cos_t, 5);
          amb = Eigen::Vector3d::Constant(opt.sky_radiance * (1.0 - R));
        } else {
          // Total internal reflection: the surface mirrors the pool.
          const Eigen::Vector3d d2(d.x(), d.y(), -d.z());
          const Hit h2 = scene.intersect_pool(Ray{h.point, d2}, 1e-6);
          if (h2.hit() && h2.material != Material::kSurface) {
            const double fp = (h.t + h2.t) * pixel_angle / std::max(0.15, std::abs(h2.normal.dot(d2)));
            shade(texture.albedo(h2.point, h2.normal, fp), h2.point, h2.normal, d2, pool.water_depth_m, dcam, 0, 1, amb, dir);
            z_total += h2.t;
            lit_point = h2.point;
            caustic = true;
          } else {
            z_total = 1e3;
          }
        }
      } else {
        const double fp = h.t * pixel_angle / std::max(0.15, std::abs(h.normal.dot(d)));
        shade(texture.albedo(h.point, h.normal, fp), h.point, h.normal, d, pool.water_depth_m, dcam, 0, 1, amb, dir);
        caustic = true;
      }
      const double z_eff = z_total * range_mult[i];
      e.bg_zeff[i] = static_cast<float>(z_eff);
      Eigen::Vector3d att, bk;
      water_path(z_eff, att, bk);
      for (int c = 0; c < 3; ++c) {
        e.bg_direct[3 * i + c] = static_cast<float>(dir[c] * att[c]);
        e.bg_rest[3 * i + c] = static_cast<float>(amb[c] * att[c] + bk[c]);
      }
      if (caustic && dir.maxCoeff() > 0) {
        e.bg_caustic[3 * i] = static_cast<float>(lit_point.x());
        e.bg_caustic[3 * i + 1] = static_cast<float>(lit_point.y());
        e.bg_caustic[3 * i + 2] = static_cast<float>(pool.water_depth_m - lit_point.z());
      }
    }
  }

  // Region of the image that can show the target: projected bounding cube of its sphere.
  cv::Rect target_roi(const Scene& scene, const Eye& e) const {
    const Eigen::Isometry3d T_opt_world = e.T_world_opt.inverse();
    const Eigen::Vector3d c = scene.bounding_center();
    const double R = scene.bounding_radius();
    double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p = c + R * Eigen::Vector3d((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1);
      const Eigen::Vector3d X = T_opt_world * p;
      if (X.z() < 0.02) return cv::Rect(0, 0, W, H);  // cube reaches behind the camera: whole image
      const Eigen::Vector2d uv = project(X);
      u0 = std::min(u0, uv.x()), v0 = std::min(v0, uv.y());
      u1 = std::max(u1, uv.x()), v1 = std::max(v1, uv.y());
    }
    const int a = std::max(0, static_cast<int>(std::floor(u0)) - 2), b = std::max(0, static_cast<int>(std::floor(v0)) - 2);
    const int a1 = std::min(W, static_cast<int>(std::ceil(u1)) + 3), b1 = std::min(H, static_cast<int>(std::ceil(v1)) + 3);
    if (a1 <= a || b1 <= b) return cv::Rect();
    return cv::Rect(a, b, a1 - a, b1 - b);
  }

  Eigen::Vector3d albedo_of(Material m) const {
    switch (m) {
      case Material::kHull: return opt.hull_rgb;
      case Material::kThruster: return opt.thruster_rgb;
      case Material::kPropeller: return opt.propeller_rgb;
      case Material::kFrame: return opt.frame_rgb;
      default: return Eigen::Vector3d::Constant(0.5);
    }
  }

  // Attenuated colour (water path included) of a target hit.
  Eigen::Vector3d target_colour(const Scene& scene, const Hit& h, const Eigen::Vector3d& d, double z_eff) const {
    const PoolGeometry& pool = scene.pool();
    Eigen::Vector3d amb, dir;
    const bool frame = h.material == Material::kFrame;
    shade(albedo_of(h.material), h.point, h.normal, d, pool.water_depth_m, cam_depth(pool),
          frame ? opt.frame_specular : 0.0, opt.frame_shininess, amb, dir);
    Eigen::Vector3d att, bk;
    water_path(z_eff, att, bk);
    return (amb + dir).cwiseProduct(att) + bk;
  }

  void build_target(const Scene& scene, Eye& e) {
    e.roi = target_roi(scene, e);
    const std::size_t n = static_cast<std::size_t>(e.roi.area());
    e.tg_hit.assign(n, 0);
    e.tg_t.assign(n, kInf);
    e.tg_col.assign(3 * n, 0.f);
    e.tg_behind.assign(3 * n, 0.f);
    e.tg_theta.assign(n, 0.f);
    e.tg_rho.assign(n, 0.f);
    e.tg_zeff.assign(n, 0.f);
    e.tg_prop.assign(n, -1);
    if (n == 0) return;
    const Eigen::Vector3d o = e.T_world_opt.translation();
    const Eigen::Vector3d r_axis = scene.pose().right();
    const double prop_r = 0.5 * scene.target().propeller_diameter_m;
    for (int v = e.roi.y; v < e.roi.y + e.roi.height; ++v)
      for (int u = e.roi.x; u < e.roi.x + e.roi.width; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        const std::size_t j = static_cast<std::size_t>(v - e.roi.y) * e.roi.width + (u - e.roi.x);
        const Eigen::Vector3d d = ray_world(e, i);
        const double t_bg = e.bg_t[i];
        const Hit h = scene.intersect_target(Ray{o, d}, 1e-6, std::isfinite(t_bg) ? t_bg : 1e3);
        if (!h.hit()) continue;
        e.tg_hit[j] = 1;
        e.tg_t[j] = static_cast<float>(h.t);
        const double z_eff = h.t * range_mult[i];
        e.tg_zeff[j] = static_cast<float>(z_eff);
        const Eigen::Vector3d col = target_colour(scene, h, d, z_eff);
        for (int c = 0; c < 3; ++c) e.tg_col[3 * j + c] = static_cast<float>(col[c]);
        if (h.material == Material::kPropeller && h.part >= 0) {
          e.tg_prop[j] = static_cast<std::int8_t>(h.part);
          const Eigen::Vector3d q = h.point - scene.propeller_center(h.part);
          e.tg_theta[j] = static_cast<float>(std::atan2(q.z(), q.dot(r_axis)));
          e.tg_rho[j] = static_cast<float>(q.norm() / prop_r);
          // What shows between the blades: the housing behind the disc, or the pool.
          const Hit b = scene.intersect_target(Ray{o, d}, h.t + 1e-4, std::isfinite(t_bg) ? t_bg : 1e3);
          Eigen::Vector3d behind;
          if (b.hit()) {
            behind = target_colour(scene, b, d, b.t * range_mult[i]);
          } else {
            for (int c = 0; c < 3; ++c) behind[c] = e.bg_direct[3 * i + c] + e.bg_rest[3 * i + c];
          }
          for (int c = 0; c < 3; ++c) e.tg_behind[3 * j + c] = static_cast<float>(behind[c]);
        }
      }
    shrink_roi_to_hits(e);
  }

  // Keeps only the bounding box of the pixels that hit the target (the per-frame layer work
  // scales with the region's area).
  static void shrink_roi_to_hits(Eye& e) {
    int x0 = e.roi.width, y0 = e.roi.height, x1 = -1, y1 = -1;
    for (int y = 0; y < e.roi.height; ++y)
      for (int x = 0; x < e.roi.width; ++x)
        if (e.tg_hit[static_cast<std::size_t>(y) * e.roi.width + x]) {
          x0 = std::min(x0, x), x1 = std::max(x1, x);
          y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
    const cv::Rect tight = x1 < 0 ? cv::Rect() : cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
    if (tight.area() == e.roi.area()) return;
    const auto compact = [&](auto& v, int ch) {
      std::remove_reference_t<decltype(v)> out(static_cast<std::size_t>(tight.area()) * ch);
      for (int y = 0; y < tight.height; ++y)
        for (int x = 0; x < tight.width; ++x)
          for (int c = 0; c < ch; ++c)
            out[(static_cast<std::size_t>(y) * tight.width + x) * ch + c] =
                v[(static_cast<std::size_t>(y + tight.y) * e.roi.width + (x + tight.x)) * ch + c];
      v.swap(out);
    };
    compact(e.tg_hit, 1);
    compact(e.tg_t, 1);
    compact(e.tg_col, 3);
    compact(e.tg_behind, 3);
    compact(e.tg_theta, 1);
    compact(e.tg_rho, 1);
    compact(e.tg_zeff, 1);
    compact(e.tg_prop, 1);
    e.roi = cv::Rect(e.roi.x + tight.x, e.roi.y + tight.y, tight.width, tight.height);
  }

  // Share of the blade pattern covering polar angle theta during the exposure.
  double blade_coverage(double theta, double rho, double phase, double sweep) const {
    if (rho < 0.25) return 1.0;  // hub
    const double P = 2.0 * M_PI / opt.propeller_blades;
    const double g = opt.blade_fraction * P;
    double a = theta - phase;
    a -= std::floor(a / (2 * M_PI)) * 2 * M_PI;
    if (sweep < 1e-6) {
      const double r = a - std::floor(a / P) * P;
      return r < g ? 1.0 : 0.0;
    }
    return (pulse_integral(a + sweep, P, g) - pulse_integral(a, P, g)) / sweep;
  }

  void splat(cv::Mat& img, const cv::Mat& depth, const Eigen::Vector2d& uv, double r_px, double range,
             const Eigen::Vector3f& col) const {
    if (r_px < 0.6) {
      // Sub-pixel: coverage pi r^2 spread bilinearly over the four nearest pixels.
      const double a = std::min(1.0, M_PI * r_px * r_px);
      const int u0 = static_cast<int>(std::floor(uv.x())), v0 = static_cast<int>(std::floor(uv.y()));
      const double fu = uv.x() - u0, fv = uv.y() - v0;
      for (int dv = 0; dv <= 1; ++dv)
        for (int du = 0; du <= 1; ++du) {
          const int u = u0 + du, v = v0 + dv;
          if (u < 0 || v < 0 || u >= W || v >= H) continue;
          if (depth.at<float>(v, u) <= range) continue;
          const double w = a * (du ? fu : 1 - fu) * (dv ? fv : 1 - fv);
          auto& p = img.at<cv::Vec3f>(v, u);
          for (int c = 0; c < 3; ++c) p[c] = static_cast<float>((1 - w) * p[c] + w * col[c]);
        }
      return;
    }
    const int u0 = std::max(0, static_cast<int>(std::floor(uv.x() - r_px - 1)));
    const int u1 = std::min(W - 1, static_cast<int>(std::ceil(uv.x() + r_px + 1)));
    const int v0 = std::max(0, static_cast<int>(std::floor(uv.y() - r_px - 1)));
    const int v1 = std::min(H - 1, static_cast<int>(std::ceil(uv.y() + r_px + 1)));
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        if (depth.at<float>(v, u) <= range) continue;
        const double dist = std::hypot(u - uv.x(), v - uv.y());
        const double w = std::clamp(r_px + 0.5 - dist, 0.0, 1.0);
        if (w <= 0) continue;
        auto& p = img.at<cv::Vec3f>(v, u);
        for (int c = 0; c < 3; ++c) p[c] = static_cast<float>((1 - w) * p[c] + w * col[c]);
      }
  }

  struct Particle {
    Eigen::Vector3d p;
    double diameter;
    double albedo;
    double glint;  // extra brightness of an air bubble (total reflection at its rim)
  };

  std::vector<Particle> draw_particles(const Scene& scene, const Eigen::Isometry3d& T_world_head,
                                       const std::array<ThrusterState, 2>& thrusters, Rng& rng) const {
    std::vector<Particle> out;
    const PoolGeometry& pool = scene.pool();
    const auto in_water = [&](const Eigen::Vector3d& p) {
      return p.z() > 0 && p.z() < pool.water_depth_m && p.x() > 0 && p.x() < pool.size_x_m && p.y() > 0 &&
             p.y() < pool.size_y_m;
    };
    // Jets: entrained particles and air bubbles, more near the propeller, spreading with S.
    const Eigen::Vector3d f = scene.pose().forward();
    const double prop_r = 0.5 * scene.target().propeller_diameter_m;
    for (int i = 0; i < 2; ++i) {
      const double share = std::abs(thrusters[i].thrust_n) / opt.jet_reference_thrust_n;
      const int n = static_cast<int>(std::lround(opt.jet_particles_full_thrust * std::min(2.0, share)));
      const Eigen::Vector3d axis = thrusters[i].thrust_n >= 0 ? Eigen::Vector3d(-f) : f;
      const Eigen::Vector3d c0 = scene.propeller_center(i);
      const Eigen::Vector3d e1 = axis.unitOrthogonal();
      const Eigen::Vector3d e2 = axis.cross(e1);
      for (int k = 0; k < n; ++k) {
        const double s = opt.jet_length_m * std::pow(rng.uniform(), 1.5);
        const double sd = 0.5 * prop_r + opt.jet_spread * s;
        Particle q;
        q.p = c0 + axis * s + e1 * (sd * rng.normal()) + e2 * (sd * rng.normal());
        const bool bubble = rng.bernoulli(opt.bubble_fraction);
        q.diameter = opt.jet_particle_diameter_m * std::exp(0.4 * rng.normal());
        q.albedo = bubble ? 0.9 : 0.45;
        q.glint = bubble ? 0.5 : 0.0;
        if (in_water(q.p)) out.push_back(q);
      }
    }
    // Marine snow: Poisson count in the view frustum up to snow_max_range_m, uniform in volume.
    const Eigen::Isometry3d T_opt = eyes[0].T_world_opt;
    const Eigen::Vector3d mid = 0.5 * (eyes[0].T_world_opt.translation() + eyes[1].T_world_opt.translation());
    const double tx = 0.5 * W / K.fx_px * 1.05, ty = 0.5 * H / K.fy_px * 1.05;
    const double Rm = opt.snow_max_range_m;
    const double volume = 4.0 * tx * ty * Rm * Rm * Rm / 3.0;
    const double mean = water.particle_density_per_m3 * volume;
    const int count = std::max(0, static_cast<int>(std::lround(mean + std::sqrt(mean) * rng.normal())));
    const Eigen::Vector3d half_base = 0.5 * (eyes[1].T_world_opt.translation() - eyes[0].T_world_opt.translation());
    (void)T_world_head;
    for (int k = 0; k < count; ++k) {
      const double Z = Rm * std::cbrt(rng.uniform());
      const Eigen::Vector3d X((2 * rng.uniform() - 1) * tx * Z, (2 * rng.uniform() - 1) * ty * Z, Z);
      Particle q;
      q.p = mid + T_opt.linear() * X + half_base * (2 * rng.uniform() - 1);
      q.diameter = opt.snow_diameter_m * std::exp(0.5 * rng.normal());
      q.albedo = opt.snow_albedo;
      q.glint = 0.0;
      if (in_water(q.p)) out.push_back(q);
    }
    return out;
  }

  StereoImages render(const Scene& scene, const Eigen::Isometry3d& T_world_head, double t_s,
                      const std::array<ThrusterState, 2>& thrusters, Rng& rng, CameraTruth* truth) {
    const PoolGeometry& pool = scene.pool();
    if (!caustics) {
      Rng rc(seed ^ 0xca05711cull);
      caustics = std::make_unique<CausticMap>(pool.size_x_m, pool.size_y_m, opt.caustic_texel_m, opt.caustic_wavelength_m,
                                              opt.caustic_slope_rms, opt.caustic_waves, opt.caustic_speed_factor, rc);
    }
    caustics->update(t_s);
    const std::size_t N = static_cast<std::size_t>(W) * H;

    // --- per-frame random draws, in a fixed order ---
    // Three normals are skipped: they drew the camera's own target vibration, which no other
    // sensor saw (removed: the leader's vibration is LeaderMotion's, in scene.pose()). Skipping
    // them keeps the noise seed, and so every simulated dataset's bytes, as they were.
    for (int k = 0; k < 3; ++k) rng.normal();
    const std::uint64_t noise_seed = rng.next_u64();

    // --- caches ---
    eyes[0].T_world_opt = T_world_head * rig.T_head_left_optical();
    eyes[1].T_world_opt = T_world_head * rig.T_head_right_optical();
    bool bg_rebuilt = false;
    for (auto& e : eyes)
      if (!e.bg_valid || e.bg_head != T_world_head.matrix()) {
        build_background(scene, e);
        e.cz_pixel.clear();
        e.cz_at.clear();
        for (std::size_t i = 0; i < N; ++i)
          if (e.bg_caustic[3 * i + 2] >= 0) {
            e.cz_pixel.push_back(static_cast<std::uint32_t>(i));
            e.cz_at.push_back(caustics->locate(e.bg_caustic[3 * i], e.bg_caustic[3 * i + 1], e.bg_caustic[3 * i + 2]));
          }
        e.bg_valid = true;
        e.bg_head = T_world_head.matrix();
        bg_rebuilt = true;
      }
    const TargetPose& pose = scene.pose();
    const Eigen::Vector3d origin = pose.origin();
    const TargetGeometry& g = scene.target();
    const bool same_geom = tg_valid && g.hull_radius_m == tg_geom.hull_radius_m && g.hull_length_m == tg_geom.hull_length_m &&
                           g.hull_gap_m == tg_geom.hull_gap_m && g.thruster_spacing_m == tg_geom.thruster_spacing_m &&
                           g.thruster_radius_m == tg_geom.thruster_radius_m &&
                           g.thruster_length_m == tg_geom.thruster_length_m &&
                           g.propeller_diameter_m == tg_geom.propeller_diameter_m &&
                           g.frame_half_width_m == tg_geom.frame_half_width_m && g.frame_bar_m == tg_geom.frame_bar_m &&
                           g.frame_post_s_m == tg_geom.frame_post_s_m &&
                           g.frame_top_above_surface_m == tg_geom.frame_top_above_surface_m;
    Eigen::Vector3d rel = Eigen::Vector3d::Zero();
    bool recast = true;
    if (same_geom && pose.heading_rad == tg_heading && T_world_head.linear() == tg_head_R && !bg_rebuilt) {
      rel = (origin - tg_origin) - (T_world_head.translation() - tg_head_t);
      recast = rel.norm() > opt.shift_limit_m;
    } else if (same_geom && pose.heading_rad == tg_heading && T_world_head.linear() == tg_head_R) {
      // The background moved (head heave): the target may still be shifted if the move is small.
      rel = (origin - tg_origin) - (T_world_head.translation() - tg_head_t);
      recast = rel.norm() > opt.shift_limit_m;
    }
    if (recast) {
      for (auto& e : eyes) build_target(scene, e);
      tg_valid = true;
      tg_head_R = T_world_head.linear();
      tg_head_t = T_world_head.translation();
      tg_origin = origin;
      tg_heading = pose.heading_rad;
      tg_geom = g;
      rel.setZero();
    }
    const Eigen::Vector3d delta = rel;  // target displacement relative to the cached layer

    // --- per eye: background, target layer, depth ---
    std::array<cv::Mat, 2> img, depth, mask;
    const float cs = static_cast<float>(water.caustic_strength);
    const float cmax = static_cast<float>(opt.caustic_max_gain);
    const double sweep = 2.0 * M_PI * opt.exposure_time_s;
    for (int k = 0; k < 2; ++k) {
      Eye& e = eyes[k];
      e.img.create(H, W, CV_32FC3);
      e.depth.create(H, W, CV_32F);
      img[k] = e.img;
      depth[k] = e.depth;
      mask[k] = cv::Mat::zeros(H, W, CV_8U);
      float* I = img[k].ptr<float>();
      float* D = depth[k].ptr<float>();
      const float* rest = e.bg_rest.data();
      const float* direct = e.bg_direct.data();
      for (std::size_t i = 0; i < 3 * N; ++i) I[i] = rest[i] + direct[i];
      std::copy(e.bg_t.begin(), e.bg_t.end(), D);
      for (std::size_t q = 0; q < e.cz_pixel.size(); ++q) {
        const std::size_t i = e.cz_pixel[q];
        const float extra = cs * (caustics->gain(e.cz_at[q], cmax) - 1.f);
        for (int c = 0; c < 3; ++c) I[3 * i + c] += extra * direct[3 * i + c];
      }
      if (e.roi.area() == 0) continue;
      // Target layer (premultiplied RGBA + range), then shifted by the small relative motion.
      e.layer.create(e.roi.height, e.roi.width, CV_32FC4);
      e.layer.setTo(cv::Scalar::all(0));
      e.lrange.create(e.roi.height, e.roi.width, CV_32F);
      e.lrange.setTo(cv::Scalar(0));
      cv::Mat& layer = e.layer;
      cv::Mat& lrange = e.lrange;
      for (int y = 0; y < e.roi.height; ++y) {
        auto* L = layer.ptr<cv::Vec4f>(y);
        float* R = lrange.ptr<float>(y);
        for (int x = 0; x < e.roi.width; ++x) {
          const std::size_t j = static_cast<std::size_t>(y) * e.roi.width + x;
          if (!e.tg_hit[j]) continue;
          float c3[3] = {e.tg_col[3 * j], e.tg_col[3 * j + 1], e.tg_col[3 * j + 2]};
          const int part = e.tg_prop[j];
          if (part >= 0) {
            const double spin = thrusters[part].spin_hz;
            const double phase = 2.0 * M_PI * spin * t_s;
            const double cov = blade_coverage(e.tg_theta[j], e.tg_rho[j], spin >= 0 ? phase : -phase, sweep * std::abs(spin));
            for (int c = 0; c < 3; ++c)
              c3[c] = static_cast<float>(cov * c3[c] + (1 - cov) * e.tg_behind[3 * j + c]);
          }
          L[x] = cv::Vec4f(c3[0], c3[1], c3[2], 1.f);
          R[x] = e.tg_t[j];
        }
      }
      // Image shift of the displacement, at the target's centre depth.
      const Eigen::Vector3d Xc = e.T_world_opt.inverse() * scene.bounding_center();
      double du = 0, dv = 0;
      if (Xc.z() > 0.05) {
        const Eigen::Vector3d dc = e.T_world_opt.linear().transpose() * delta;
        du = K.fx_px * (dc.x() * Xc.z() - Xc.x() * dc.z()) / (Xc.z() * Xc.z());
        dv = K.fy_px * (dc.y() * Xc.z() - Xc.y() * dc.z()) / (Xc.z() * Xc.z());
      }
      const int m = static_cast<int>(std::ceil(std::max(std::abs(du), std::abs(dv)))) + 1;
      const cv::Rect dst = cv::Rect(e.roi.x - m, e.roi.y - m, e.roi.width + 2 * m, e.roi.height + 2 * m) & cv::Rect(0, 0, W, H);
      cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, dst.x - e.roi.x - du, 0, 1, dst.y - e.roi.y - dv);
      cv::Mat wl, wr;
      cv::warpAffine(layer, wl, M, dst.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT);
      cv::warpAffine(lrange, wr, M, dst.size(), cv::INTER_NEAREST | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT);
      for (int y = 0; y < dst.height; ++y) {
        const auto* L = wl.ptr<cv::Vec4f>(y);
        const float* R = wr.ptr<float>(y);
        auto* P = img[k].ptr<cv::Vec3f>(dst.y + y) + dst.x;
        float* Dp = depth[k].ptr<float>(dst.y + y) + dst.x;
        auto* Mp = mask[k].ptr<std::uint8_t>(dst.y + y) + dst.x;
        for (int x = 0; x < dst.width; ++x) {
          const float a = L[x][3];
          if (a <= 0) continue;
          for (int c = 0; c < 3; ++c) P[x][c] = L[x][c] + (1 - a) * P[x][c];
          if (a >= 0.5f && R[x] > 0) {
            Dp[x] = R[x];
            Mp[x] = 255;
          }
        }
      }
    }

    // --- particles (the same 3D points for both eyes) ---
    const std::vector<Particle> particles = draw_particles(scene, T_world_head, thrusters, rng);
    const double dcam = cam_depth(pool);
    const double amb = opt.ambient_fraction;
    for (int k = 0; k < 2; ++k) {
      const Eigen::Isometry3d T_opt_world = eyes[k].T_world_opt.inverse();
      const Eigen::Vector3d o = eyes[k].T_world_opt.translation();
      for (const Particle& q : particles) {
        const Eigen::Vector3d X = T_opt_world * q.p;
        if (X.z() < 0.03) continue;
        const Eigen::Vector2d uv = project(X);
        if (uv.x() < -2 || uv.y() < -2 || uv.x() > W + 1 || uv.y() > H + 1) continue;
        const double range = (q.p - o).norm();
        const int ui = std::clamp(static_cast<int>(std::lround(uv.x())), 0, W - 1);
        const int vi = std::clamp(static_cast<int>(std::lround(uv.y())), 0, H - 1);
        const double z_eff = range * range_mult[static_cast<std::size_t>(vi) * W + ui];
        Eigen::Vector3d att, bk;
        water_path(z_eff, att, bk);
        Eigen::Vector3f col;
        for (int c = 0; c < 3; ++c) {
          const double E = opt.illumination *
                           std::exp(-opt.downwelling_k_factor * water.beta_d_per_m[c] * (pool.water_depth_m - q.p.z() - dcam));
          // A small sphere lit from above and around: a quarter of the direct light plus half the ambient.
          const double J = q.albedo * E * (0.5 * amb + 0.25 * (1 - amb) + q.glint);
          col[c] = static_cast<float>(J * att[c] + bk[c]);
        }
        splat(img[k], depth[k], uv, 0.5 * q.diameter * K.fx_px / X.z(), range, col);
      }
    }

    // --- forward scatter (blur growing with range) ---
    if (water.forward_scatter_px_per_m > 0) {
      const double scale = water.forward_scatter_px_per_m * W / opt.forward_scatter_reference_width_px;
      static const double levels[] = {0.0, 0.75, 1.5, 3.0, 6.0, 12.0};
      for (int k = 0; k < 2; ++k) {
        std::vector<float> sig(N);
        float smax = 0;
        const float* D = depth[k].ptr<float>();
        for (std::size_t i = 0; i < N; ++i) {
          const float z = std::isfinite(D[i]) ? std::min(D[i], 20.f) : 20.f;
          sig[i] = static_cast<float>(scale * z * range_mult[i]);
          smax = std::max(smax, sig[i]);
        }
        std::vector<cv::Mat> blurred{img[k]};
        for (int l = 1; l < 6 && levels[l - 1] < smax; ++l) {
          cv::Mat b;
          cv::GaussianBlur(img[k], b, cv::Size(0, 0), levels[l]);
          blurred.push_back(b);
        }
        cv::Mat out(H, W, CV_32FC3);
        float* O = out.ptr<float>();
        const int nl = static_cast<int>(blurred.size());
        for (std::size_t i = 0; i < N; ++i) {
          int l = 0;
          while (l + 1 < nl && levels[l + 1] < sig[i]) ++l;
          const float* A = blurred[l].ptr<float>();
          if (l + 1 >= nl) {
            for (int c = 0; c < 3; ++c) O[3 * i + c] = A[3 * i + c];
            continue;
          }
          const float* B = blurred[l + 1].ptr<float>();
          const float w = static_cast<float>((sig[i] - levels[l]) / (levels[l + 1] - levels[l]));
          for (int c = 0; c < 3; ++c) O[3 * i + c] = (1 - w) * A[3 * i + c] + w * B[3 * i + c];
        }
        img[k] = out;
      }
    }

    // --- camera motion blur during the exposure (moving head, e.g. river heave) ---
    Eigen::Vector3d head_velocity = Eigen::Vector3d::Zero();
    if (have_prev && t_s > prev_t) head_velocity = (T_world_head.translation() - prev_head_t) / (t_s - prev_t);
    have_prev = true;
    prev_t = t_s;
    prev_head_t = T_world_head.translation();
    if (head_velocity.norm() * opt.exposure_time_s > 1e-5) {
      for (int k = 0; k < 2; ++k) {
        std::vector<float> zs;
        for (int v = 0; v < H; v += 8)
          for (int u = 0; u < W; u += 8) {
            const float z = depth[k].at<float>(v, u);
            if (std::isfinite(z)) zs.push_back(z);
          }
        if (zs.empty()) continue;
        std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
        const double z_med = std::max(0.05f, zs[zs.size() / 2]);
        const Eigen::Vector3d vc = eyes[k].T_world_opt.linear().transpose() * head_velocity;
        const double bu = -K.fx_px * vc.x() * opt.exposure_time_s / z_med;
        const double bv = -K.fy_px * vc.y() * opt.exposure_time_s / z_med;
        const double len = std::hypot(bu, bv);
        if (len < 0.5) continue;
        const int ks = 2 * static_cast<int>(std::ceil(0.5 * len)) + 1;
        cv::Mat ker = cv::Mat::zeros(ks, ks, CV_32F);
        const int steps = 4 * ks;
        for (int s = 0; s <= steps; ++s) {
          const double a = static_cast<double>(s) / steps - 0.5;
          const int x = std::clamp(static_cast<int>(std::lround(ks / 2 + a * bu)), 0, ks - 1);
          const int y = std::clamp(static_cast<int>(std::lround(ks / 2 + a * bv)), 0, ks - 1);
          ker.at<float>(y, x) += 1.f;
        }
        ker /= cv::sum(ker)[0];
        cv::filter2D(img[k], img[k], -1, ker, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
      }
    }

    // --- sensor: exposure, vignetting, shot + read noise, gamma, 8 bit BGR ---
    cv::RNG cvrng(noise_seed);
    StereoImages out;
    const float inv_gamma = static_cast<float>(1.0 / opt.gamma);
    const float read2 = static_cast<float>(opt.read_noise_sigma * opt.read_noise_sigma);
    const float shot2 = static_cast<float>(opt.shot_noise_sigma_full_scale * opt.shot_noise_sigma_full_scale);
    // Gamma table on a fine grid: 4096 steps over [0, 1].
    std::vector<std::uint8_t> lut(4097);
    for (int i = 0; i <= 4096; ++i)
      lut[static_cast<std::size_t>(i)] = cv::saturate_cast<std::uint8_t>(255.0 * std::pow(i / 4096.0, inv_gamma));
    for (int k = 0; k < 2; ++k) {
      cv::Mat& noise = eyes[k].noise;
      noise.create(H, W, CV_32FC3);
      cvrng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
      cv::Mat o8(H, W, CV_8UC3);
      const float* I = img[k].ptr<float>();
      const float* Z = noise.ptr<float>();
      std::uint8_t* O = o8.ptr<std::uint8_t>();
      const float ex = static_cast<float>(opt.exposure);
      for (std::size_t i = 0; i < N; ++i) {
        const float vg = vignette[i] * ex;
        for (int c = 0; c < 3; ++c) {
          const float s = std::max(0.f, I[3 * i + c] * vg);
          float y = s + Z[3 * i + c] * std::sqrt(read2 + shot2 * s);
          y = std::clamp(y, 0.f, 1.f);
          O[3 * i + (2 - c)] = lut[static_cast<std::size_t>(y * 4096.f + 0.5f)];  // RGB -> BGR
        }
      }
      (k == 0 ? out.left : out.right) = o8;
    }

    if (truth) {
      truth->target_recast = recast;
      const std::vector<Eigen::Vector3d> samples = scene.surface_samples(100);
      const int ring = std::max(4, W / 40);
      for (int k = 0; k < 2; ++k) {
        truth->depth_m[k] = depth[k].clone();
        truth->target_mask[k] = mask[k];
        const Eigen::Isometry3d T_opt_world = eyes[k].T_world_opt.inverse();
        int seen = 0, inside = 0;
        for (const auto& p : samples) {
          if (p.z() >= pool.water_depth_m) continue;
          const Eigen::Vector3d X = T_opt_world * p;
          if (X.z() <= 0.01) continue;
          ++seen;
          const Eigen::Vector2d uv = project(X);
          if (uv.x() >= -0.5 && uv.y() >= -0.5 && uv.x() < W - 0.5 && uv.y() < H - 0.5) ++inside;
        }
        truth->fraction_in_view[k] = seen ? static_cast<double>(inside) / seen : 0.0;
        const cv::Mat& im = k == 0 ? out.left : out.right;
        truth->contrast[k] = target_contrast(im, mask[k], ring, &truth->background_contrast[k]);
      }
    }
    return out;
  }
};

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
