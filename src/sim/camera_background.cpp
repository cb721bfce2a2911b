#include "camera_render.hpp"

#include <algorithm>

namespace trifuse::sim {

using namespace camera_detail;

// The pool as seen along every pixel's ray from one eye: range, direct light (which the
// caustics modulate per frame), the rest (ambient and backscatter), where the caustics act.
void StereoCameraModel::Impl::build_background(const Scene& scene, Eye& e) {
  const std::size_t N = static_cast<std::size_t>(W) * H;
  e.bg_t.assign(N, kInf);
  e.bg_direct.assign(3 * N, 0.f);
  e.bg_rest.assign(3 * N, 0.f);
  e.bg_caustic.assign(3 * N, -1.f);
  e.bg_zeff.assign(N, 0.f);
  const PoolGeometry& pool = scene.pool();
  const double dcam = cam_depth(pool);
  const Eigen::Vector3d o = e.T_world_opt.translation();
  for (std::size_t i = 0; i < N; ++i) {
    const Eigen::Vector3d d = ray_world(e, i);
    const Hit h = scene.intersect_pool(Ray{o, d});
    if (!h.hit()) continue;
    e.bg_t[i] = static_cast<float>(h.t);
    const BackgroundLight b = background_light(scene, h, d, dcam);
    const Eigen::Vector3d& amb = b.amb;
    const Eigen::Vector3d& dir = b.dir;
    const Eigen::Vector3d& lit_point = b.lit_point;
    const double z_eff = b.z_total * range_mult[i];
    e.bg_zeff[i] = static_cast<float>(z_eff);
    Eigen::Vector3d att, bk;
    water_path(z_eff, att, bk);
    for (int c = 0; c < 3; ++c) {
      e.bg_direct[3 * i + c] = static_cast<float>(dir[c] * att[c]);
      e.bg_rest[3 * i + c] = static_cast<float>(amb[c] * att[c] + bk[c]);
    }
    if (b.caustic && dir.maxCoeff() > 0) {
      e.bg_caustic[3 * i] = static_cast<float>(lit_point.x());
      e.bg_caustic[3 * i + 1] = static_cast<float>(lit_point.y());
      e.bg_caustic[3 * i + 2] = static_cast<float>(pool.water_depth_m - lit_point.z());
    }
  }
}

// The light of a pool hit before the water path: a wall or the floor, or at the surface the sky
// through Snell's window or, beyond it, the pool mirrored by total internal reflection.
StereoCameraModel::Impl::BackgroundLight StereoCameraModel::Impl::background_light(const Scene& scene, const Hit& h,
                                                                                   const Eigen::Vector3d& d,
                                                                                   double dcam) const {
  const PoolGeometry& pool = scene.pool();
  const double pixel_angle = 1.0 / K.fx_px;
  const double sin_crit = 1.0 / kWaterIndex;
  const double r0 = std::pow((kWaterIndex - 1.0) / (kWaterIndex + 1.0), 2);
  BackgroundLight b;
  b.amb = Eigen::Vector3d::Zero();
  b.dir = Eigen::Vector3d::Zero();
  b.z_total = h.t;
  b.lit_point = h.point;
  b.caustic = false;
  Eigen::Vector3d& amb = b.amb;
  Eigen::Vector3d& dir = b.dir;
  double& z_total = b.z_total;
  Eigen::Vector3d& lit_point = b.lit_point;
  bool& caustic = b.caustic;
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
  return b;
}

// Sets the eyes' poses for the head; re-casts an eye's background when its head pose changed
// (and locates its caustic pixels on the map).
void StereoCameraModel::Impl::update_backgrounds(const Scene& scene, const Eigen::Isometry3d& T_world_head) {
  const std::size_t N = static_cast<std::size_t>(W) * H;
  eyes[0].T_world_opt = T_world_head * rig.T_head_left_optical();
  eyes[1].T_world_opt = T_world_head * rig.T_head_right_optical();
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
    }
}

// Eye k's background into the frame: its light with this frame's caustics, and its range.
void StereoCameraModel::Impl::compose_background(int k, Frame& f) {
  const std::size_t N = static_cast<std::size_t>(W) * H;
  const float cs = static_cast<float>(water.caustic_strength);
  const float cmax = static_cast<float>(opt.caustic_max_gain);
  std::array<cv::Mat, 2>& img = f.img;
  std::array<cv::Mat, 2>& depth = f.depth;
  std::array<cv::Mat, 2>& mask = f.mask;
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
}

}  // namespace trifuse::sim
