#include "camera_render.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace trifuse::sim {

using namespace camera_detail;

namespace {

// Integral over [0, u] of a periodic pulse of width g per period P (pulse on [0, g)).
double pulse_integral(double u, double period, double g) {
  const double n = std::floor(u / period);
  return n * g + std::clamp(u - n * period, 0.0, g);
}

bool same_geometry(const TargetGeometry& g, const TargetGeometry& c) {
  return g.hull_radius_m == c.hull_radius_m && g.hull_length_m == c.hull_length_m && g.hull_gap_m == c.hull_gap_m &&
         g.thruster_spacing_m == c.thruster_spacing_m && g.thruster_radius_m == c.thruster_radius_m &&
         g.thruster_length_m == c.thruster_length_m && g.propeller_diameter_m == c.propeller_diameter_m &&
         g.frame_half_width_m == c.frame_half_width_m && g.frame_bar_m == c.frame_bar_m &&
         g.frame_post_s_m == c.frame_post_s_m && g.frame_top_above_surface_m == c.frame_top_above_surface_m;
}

}  // namespace

// Region of the image that can show the target: projected bounding cube of its sphere.
cv::Rect StereoCameraModel::Impl::target_roi(const Scene& scene, const Eye& e) const {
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

// Ray-casts the target in its region of interest: per pixel its range, colour (water path
// included) and, on a propeller disc, the polar position and what shows between the blades.
void StereoCameraModel::Impl::build_target(const Scene& scene, Eye& e) {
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
void StereoCameraModel::Impl::shrink_roi_to_hits(Eye& e) {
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
double StereoCameraModel::Impl::blade_coverage(double theta, double rho, double phase, double sweep) const {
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

// Re-casts the target when the body, its heading or the head's orientation changed, or when the
// relative head-target displacement since the cast exceeds shift_limit_m (`recast` says which);
// otherwise returns that displacement, by which the cached layer is shifted. A moved head (river
// heave) rebuilds the background but may still shift the target.
Eigen::Vector3d StereoCameraModel::Impl::update_target(const Scene& scene, const Eigen::Isometry3d& T_world_head,
                                                       bool& recast) {
  const TargetPose& pose = scene.pose();
  const Eigen::Vector3d origin = pose.origin();
  const TargetGeometry& g = scene.target();
  Eigen::Vector3d rel = Eigen::Vector3d::Zero();
  recast = true;
  if (tg_valid && same_geometry(g, tg_geom) && pose.heading_rad == tg_heading && T_world_head.linear() == tg_head_R) {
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
  return rel;
}

// Eye k's target layer for this frame (premultiplied RGBA and range over the region of
// interest): the cached colours, the propeller discs blurred by their spin during the exposure.
void StereoCameraModel::Impl::build_target_layer(int k, const std::array<ThrusterState, 2>& thrusters, double t_s) {
  const double sweep = 2.0 * M_PI * opt.exposure_time_s;
  Eye& e = eyes[k];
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
}

// Pastes eye k's target layer into the frame, shifted by the image motion of the displacement
// `delta` at the target's centre depth (bilinear colour, nearest range).
void StereoCameraModel::Impl::paste_target_layer(const Scene& scene, int k, const Eigen::Vector3d& delta, Frame& f) {
  const Eye& e = eyes[k];
  const cv::Mat& layer = e.layer;
  const cv::Mat& lrange = e.lrange;
  std::array<cv::Mat, 2>& img = f.img;
  std::array<cv::Mat, 2>& depth = f.depth;
  std::array<cv::Mat, 2>& mask = f.mask;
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

}  // namespace trifuse::sim
