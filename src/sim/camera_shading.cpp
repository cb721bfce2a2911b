#include "camera_render.hpp"

#include <algorithm>

namespace trifuse::sim {

// Light reaching a surface element: ambient and direct parts, per channel, before the water
// path to the camera. E(depth) = illumination * exp(-K_d (depth - camera depth)).
void StereoCameraModel::Impl::shade(const Eigen::Vector3d& albedo, const Eigen::Vector3d& point,
                                    const Eigen::Vector3d& normal, const Eigen::Vector3d& view_dir, double water_depth,
                                    double depth_cam, double specular, double shininess, Eigen::Vector3d& ambient,
                                    Eigen::Vector3d& direct) const {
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
void StereoCameraModel::Impl::water_path(double z_eff, Eigen::Vector3d& att, Eigen::Vector3d& backscatter) const {
  for (int c = 0; c < 3; ++c) {
    att[c] = std::exp(-water.beta_d_per_m[c] * z_eff);
    backscatter[c] = water.b_inf_rgb[c] * (1.0 - std::exp(-water.beta_b_per_m[c] * z_eff));
  }
}

Eigen::Vector3d StereoCameraModel::Impl::albedo_of(Material m) const {
  switch (m) {
    case Material::kHull: return opt.hull_rgb;
    case Material::kThruster: return opt.thruster_rgb;
    case Material::kPropeller: return opt.propeller_rgb;
    case Material::kFrame: return opt.frame_rgb;
    default: return Eigen::Vector3d::Constant(0.5);
  }
}

// Attenuated colour (water path included) of a target hit.
Eigen::Vector3d StereoCameraModel::Impl::target_colour(const Scene& scene, const Hit& h, const Eigen::Vector3d& d,
                                                       double z_eff) const {
  const PoolGeometry& pool = scene.pool();
  Eigen::Vector3d amb, dir;
  const bool frame = h.material == Material::kFrame;
  shade(albedo_of(h.material), h.point, h.normal, d, pool.water_depth_m, cam_depth(pool),
        frame ? opt.frame_specular : 0.0, opt.frame_shininess, amb, dir);
  Eigen::Vector3d att, bk;
  water_path(z_eff, att, bk);
  return (amb + dir).cwiseProduct(att) + bk;
}

}  // namespace trifuse::sim
