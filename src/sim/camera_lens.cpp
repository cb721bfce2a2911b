#include "camera_render.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "trifuse/core/error.hpp"

namespace trifuse::sim {

using namespace camera_detail;

StereoCameraModel::Impl::Impl(const CameraSimOptions& o, const Water& w, const StereoCamera& r, std::uint64_t s)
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
  init_pixel_rays();
  init_range_field();
  eyes[0].T_world_opt.setIdentity();
  eyes[1].T_world_opt.setIdentity();
}

// The unit ray of every pixel in the optical frame, and the vignetting fall-off.
void StereoCameraModel::Impl::init_pixel_rays() {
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
}

// Non-uniform water: a smooth random multiplier on the range, fixed for the case.
void StereoCameraModel::Impl::init_range_field() {
  const std::size_t N = static_cast<std::size_t>(W) * H;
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
}

// Unit ray in the optical frame through pixel (u, v), distortion inverted by fixed-point iteration.
Eigen::Vector3d StereoCameraModel::Impl::unproject(double u, double v) const {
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
Eigen::Vector2d StereoCameraModel::Impl::project(const Eigen::Vector3d& X) const {
  double x = X.x() / X.z(), y = X.y() / X.z();
  const auto& d = K.distortion;
  const double r2 = x * x + y * y;
  const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
  return Eigen::Vector2d(K.fx_px * xd + K.cx_px, K.fy_px * yd + K.cy_px);
}

Eigen::Vector3d StereoCameraModel::Impl::ray_world(const Eye& e, std::size_t i) const {
  return e.T_world_opt.linear() * Eigen::Vector3d(ray_opt[3 * i], ray_opt[3 * i + 1], ray_opt[3 * i + 2]);
}

// Depth of the camera below the surface (mean of both eyes).
double StereoCameraModel::Impl::cam_depth(const PoolGeometry& pool) const {
  return pool.water_depth_m - 0.5 * (eyes[0].T_world_opt.translation().z() + eyes[1].T_world_opt.translation().z());
}

}  // namespace trifuse::sim
