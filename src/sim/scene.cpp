#include "trifuse/sim/scene.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace trifuse::sim {

bool is_target(Material m) {
  return m == Material::kHull || m == Material::kThruster || m == Material::kPropeller || m == Material::kFrame;
}

std::vector<Problem> PoolGeometry::validate() const {
  Problems p;
  p.require(size_x_m > 0, "size_x_m", "must be > 0");
  p.require(size_y_m > 0, "size_y_m", "must be > 0");
  p.require(water_depth_m > 0 && water_depth_m <= wall_height_m, "water_depth_m", "must be in (0, wall_height_m]");
  return p.take();
}

std::vector<Problem> TargetGeometry::validate() const {
  Problems p;
  p.require(hull_radius_m > 0, "hull_radius_m", "must be > 0");
  p.require(hull_length_m > 0, "hull_length_m", "must be > 0");
  p.require(thruster_radius_m > 0, "thruster_radius_m", "must be > 0");
  p.require(propeller_diameter_m > 0, "propeller_diameter_m", "must be > 0");
  p.require(thruster_spacing_m > propeller_diameter_m, "thruster_spacing_m",
            "must exceed propeller_diameter_m (the propellers would overlap)");
  p.require(frame_bar_m > 0, "frame_bar_m", "must be > 0");
  p.require(frame_half_width_m > hull_radius_m, "frame_half_width_m", "must exceed hull_radius_m");
  return p.take();
}

Eigen::Vector3d TargetPose::forward() const { return Eigen::Vector3d(-std::sin(heading_rad), std::cos(heading_rad), 0.0); }
Eigen::Vector3d TargetPose::right() const { return Eigen::Vector3d(std::cos(heading_rad), std::sin(heading_rad), 0.0); }

Scene::Scene(const PoolGeometry& pool, const TargetGeometry& target, const TargetPose& pose)
    : pool_(pool), target_(target), pose_(pose) {
  const Eigen::Vector3d o = pose.origin();
  const Eigen::Vector3d f = pose.forward();
  const Eigen::Vector3d r = pose.right();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const auto& g = target;

  // Hull: a cylinder along f, ahead of the propeller plane.
  cylinders_.push_back({o + f * g.hull_gap_m, f, g.hull_length_m, g.hull_radius_m, Material::kHull, -1});
  // Thrusters: housings along f, propeller discs at the rear, facing the follower.
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector3d c = o + r * ((i == 0 ? -0.5 : 0.5) * g.thruster_spacing_m);
    cylinders_.push_back({c, f, g.thruster_length_m, g.thruster_radius_m, Material::kThruster, i});
    discs_.push_back({c - f * 0.003, -f, 0.5 * g.propeller_diameter_m, Material::kPropeller, i});
  }
  // Frame: two vertical posts from below the hull to above the water, a bottom crossbar under
  // the hull (which it carries; the thrusters sit in the hull's tail), and a top bar above the
  // water.
  const double bar = g.frame_bar_m;
  const double z_bottom = o.z() - g.hull_radius_m - bar;
  const double z_top = pool.water_depth_m + g.frame_top_above_surface_m;
  Eigen::Matrix3d axes;
  axes.col(0) = r;
  axes.col(1) = f;
  axes.col(2) = z;
  const Eigen::Vector3d post_base = o + f * g.frame_post_s_m;
  for (int side = -1; side <= 1; side += 2) {
    Eigen::Vector3d c = post_base + r * (side * g.frame_half_width_m);
    c.z() = 0.5 * (z_bottom + z_top);
    boxes_.push_back({c, axes, Eigen::Vector3d(0.5 * bar, 0.5 * bar, 0.5 * (z_top - z_bottom)), Material::kFrame});
  }
  {
    Eigen::Vector3d c = post_base;
    c.z() = z_bottom + 0.5 * bar;
    boxes_.push_back({c, axes, Eigen::Vector3d(g.frame_half_width_m + 0.5 * bar, 0.5 * bar, 0.5 * bar), Material::kFrame});
    c.z() = z_top - 0.5 * bar;
    boxes_.push_back({c, axes, Eigen::Vector3d(g.frame_half_width_m + 0.5 * bar, 0.5 * bar, 0.5 * bar), Material::kFrame});
  }
  // Bounding sphere (only the submerged part matters for rays from below the surface, but the
  // whole frame is included).
  Eigen::Vector3d lo = o, hi = o;
  auto grow = [&](const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& c : cylinders_) {
    for (double s : {0.0, c.length})
      for (int k = 0; k < 8; ++k) {
        const double a = k * M_PI / 4;
        Eigen::Vector3d u = c.axis.unitOrthogonal();
        Eigen::Vector3d w = c.axis.cross(u);
        grow(c.a + c.axis * s + c.radius * (std::cos(a) * u + std::sin(a) * w));
      }
  }
  for (const auto& b : boxes_)
    for (int k = 0; k < 8; ++k) {
      Eigen::Vector3d s((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1);
      grow(b.center + b.axes * s.cwiseProduct(b.half));
    }
  bound_center_ = 0.5 * (lo + hi);
  bound_radius_ = 0.5 * (hi - lo).norm() + 1e-3;
}

namespace {

void consider(Hit& best, double t, const Ray& ray, const Eigen::Vector3d& normal, Material m, int part) {
  if (t < best.t) {
    best.t = t;
    best.point = ray.origin + t * ray.dir;
    best.normal = normal.dot(ray.dir) > 0 ? -normal : normal;
    best.material = m;
    best.part = part;
  }
}

}  // namespace

Hit Scene::intersect_target(const Ray& ray, double t_min, double t_max) const {
  Hit best;
  best.t = t_max;
  // Cull against the bounding sphere.
  const Eigen::Vector3d oc = ray.origin - bound_center_;
  const double b = oc.dot(ray.dir);
  const double c = oc.squaredNorm() - bound_radius_ * bound_radius_;
  if (c > 0 && (b > 0 || b * b - c < 0)) {
    best.t = std::numeric_limits<double>::infinity();
    return best;
  }
  for (const auto& cyl : cylinders_) {
    // Side: |(p - a) x axis| = radius with p = o + t d.
    const Eigen::Vector3d w = ray.origin - cyl.a;
    const Eigen::Vector3d dp = ray.dir - ray.dir.dot(cyl.axis) * cyl.axis;
    const Eigen::Vector3d wp = w - w.dot(cyl.axis) * cyl.axis;
    const double A = dp.squaredNorm();
    const double B = 2 * dp.dot(wp);
    const double C = wp.squaredNorm() - cyl.radius * cyl.radius;
    if (A > 1e-12) {
      const double disc = B * B - 4 * A * C;
      if (disc >= 0) {
        const double sq = std::sqrt(disc);
        for (double t : {(-B - sq) / (2 * A), (-B + sq) / (2 * A)}) {
          if (t <= t_min || t >= best.t) continue;
          const Eigen::Vector3d p = ray.origin + t * ray.dir;
          const double s = (p - cyl.a).dot(cyl.axis);
          if (s < 0 || s > cyl.length) continue;
          const Eigen::Vector3d n = (p - cyl.a - s * cyl.axis).normalized();
          consider(best, t, ray, n, cyl.material, cyl.part);
          break;
        }
      }
    }
    // Caps.
    const double dn = ray.dir.dot(cyl.axis);
    if (std::abs(dn) > 1e-12) {
      for (double s : {0.0, cyl.length}) {
        const Eigen::Vector3d cc = cyl.a + s * cyl.axis;
        const double t = (cc - ray.origin).dot(cyl.axis) / dn;
        if (t <= t_min || t >= best.t) continue;
        if ((ray.origin + t * ray.dir - cc).squaredNorm() <= cyl.radius * cyl.radius)
          consider(best, t, ray, cyl.axis, cyl.material, cyl.part);
      }
    }
  }
  for (const auto& d : discs_) {
    const double dn = ray.dir.dot(d.normal);
    if (std::abs(dn) < 1e-12) continue;
    const double t = (d.center - ray.origin).dot(d.normal) / dn;
    if (t <= t_min || t >= best.t) continue;
    if ((ray.origin + t * ray.dir - d.center).squaredNorm() <= d.radius * d.radius)
      consider(best, t, ray, d.normal, d.material, d.part);
  }
  for (const auto& bx : boxes_) {
    // Slab test in the box frame.
    const Eigen::Vector3d o = bx.axes.transpose() * (ray.origin - bx.center);
    const Eigen::Vector3d dd = bx.axes.transpose() * ray.dir;
    double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
    int axis0 = 0;
    bool miss = false;
    for (int k = 0; k < 3 && !miss; ++k) {
      if (std::abs(dd[k]) < 1e-12) {
        if (std::abs(o[k]) > bx.half[k]) miss = true;
        continue;
      }
      double ta = (-bx.half[k] - o[k]) / dd[k];
      double tb = (bx.half[k] - o[k]) / dd[k];
      if (ta > tb) std::swap(ta, tb);
      if (ta > t0) {
        t0 = ta;
        axis0 = k;
      }
      t1 = std::min(t1, tb);
      if (t0 > t1) miss = true;
    }
    if (miss || t0 <= t_min || t0 >= best.t) continue;
    consider(best, t0, ray, bx.axes.col(axis0), bx.material, -1);
  }
  if (!best.hit()) best.t = std::numeric_limits<double>::infinity();
  return best;
}

Hit Scene::intersect_pool(const Ray& ray, double t_min) const {
  Hit best;
  const auto plane = [&](int axis, double value, Material m, const Eigen::Vector3d& n) {
    const double d = ray.dir[axis];
    if (std::abs(d) < 1e-12) return;
    const double t = (value - ray.origin[axis]) / d;
    if (t <= t_min) return;
    consider(best, t, ray, n, m, -1);
  };
  plane(0, 0.0, Material::kWall, Eigen::Vector3d::UnitX());
  plane(0, pool_.size_x_m, Material::kWall, -Eigen::Vector3d::UnitX());
  plane(1, 0.0, Material::kWall, Eigen::Vector3d::UnitY());
  plane(1, pool_.size_y_m, Material::kEndWall, -Eigen::Vector3d::UnitY());
  plane(2, 0.0, Material::kFloor, Eigen::Vector3d::UnitZ());
  plane(2, pool_.water_depth_m, Material::kSurface, -Eigen::Vector3d::UnitZ());
  // From inside the water box the nearest plane crossed is the exit point.
  return best;
}

Hit Scene::intersect(const Ray& ray, double t_min, double t_max) const {
  Hit pool = intersect_pool(ray, t_min);
  const double limit = std::min(t_max, pool.t);
  Hit tgt = intersect_target(ray, t_min, limit);
  if (tgt.hit() && tgt.t < limit) return tgt;
  if (pool.t < t_max) return pool;
  return Hit{};
}

Eigen::Vector3d Scene::propeller_center(int i) const {
  return discs_.at(static_cast<std::size_t>(i)).center;
}

std::vector<Eigen::Vector3d> Scene::surface_samples(int per_part) const {
  std::vector<Eigen::Vector3d> pts;
  const double water = pool_.water_depth_m;
  // Golden-angle spiral on each cylinder side, grid on each box face: deterministic.
  for (const auto& c : cylinders_) {
    const Eigen::Vector3d u = c.axis.unitOrthogonal();
    const Eigen::Vector3d w = c.axis.cross(u);
    for (int k = 0; k < per_part; ++k) {
      const double s = (k + 0.5) / per_part * c.length;
      const double a = k * 2.399963229728653;
      pts.push_back(c.a + c.axis * s + c.radius * (std::cos(a) * u + std::sin(a) * w));
    }
  }
  for (const auto& d : discs_) {
    const Eigen::Vector3d u = d.normal.unitOrthogonal();
    const Eigen::Vector3d w = d.normal.cross(u);
    for (int k = 0; k < per_part / 4; ++k) {
      const double rr = d.radius * std::sqrt((k + 0.5) / (per_part / 4));
      const double a = k * 2.399963229728653;
      pts.push_back(d.center + rr * (std::cos(a) * u + std::sin(a) * w));
    }
  }
  for (const auto& b : boxes_) {
    for (int k = 0; k < per_part; ++k) {
      const double s = (k + 0.5) / per_part * 2 - 1;
      // Samples along the box's longest axis, on its centre line: enough to tell in or out of view.
      int longest = 0;
      for (int a = 1; a < 3; ++a)
        if (b.half[a] > b.half[longest]) longest = a;
      Eigen::Vector3d local = Eigen::Vector3d::Zero();
      local[longest] = s * b.half[longest];
      const Eigen::Vector3d p = b.center + b.axes * local;
      if (p.z() <= water) pts.push_back(p);  // what is above the water is not seen from below
    }
  }
  return pts;
}

}  // namespace trifuse::sim
