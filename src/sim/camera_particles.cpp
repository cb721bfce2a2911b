#include "camera_render.hpp"

#include <algorithm>

namespace trifuse::sim {

// Draws a particle of radius r_px at uv into img where it is nearer than the depth buffer:
// sub-pixel ones spread their coverage bilinearly, larger ones as an anti-aliased disc.
void StereoCameraModel::Impl::splat(cv::Mat& img, const cv::Mat& depth, const Eigen::Vector2d& uv, double r_px,
                                    double range, const Eigen::Vector3f& col) const {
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

// This frame's particles (the same 3D points for both eyes): bubbles and entrained particles
// in the running jets, and marine snow in the view frustum.
std::vector<StereoCameraModel::Impl::Particle> StereoCameraModel::Impl::draw_particles(
    const Scene& scene, const Eigen::Isometry3d& T_world_head, const std::array<ThrusterState, 2>& thrusters,
    Rng& rng) const {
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

// Splats the particles into both eyes: each a small sphere lit from above and around, seen
// through its own water path.
void StereoCameraModel::Impl::render_particles(const Scene& scene, const std::vector<Particle>& particles,
                                               Frame& f) const {
  const PoolGeometry& pool = scene.pool();
  std::array<cv::Mat, 2>& img = f.img;
  std::array<cv::Mat, 2>& depth = f.depth;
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
}

}  // namespace trifuse::sim
