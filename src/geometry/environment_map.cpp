#include "trifuse/geometry/environment_map.hpp"

#include <cmath>
#include <stdexcept>

#include <octomap/OcTree.h>

#include "trifuse/core/error.hpp"

namespace trifuse::geometry {

std::vector<Problem> PoolGeometry::validate() const {
  Problems p;
  p.require(size_x_m > 0, "size_x_m", "must be > 0 (got " + format_number(size_x_m) + ")");
  p.require(size_y_m > 0, "size_y_m", "must be > 0 (got " + format_number(size_y_m) + ")");
  p.require(wall_height_m > 0, "wall_height_m", "must be > 0 (got " + format_number(wall_height_m) + ")");
  p.require(water_depth_m > 0 && water_depth_m <= wall_height_m, "water_depth_m",
            "must be in (0, wall_height_m] (got " + format_number(water_depth_m) + ")");
  return p.take();
}

std::vector<Problem> EnvironmentMapOptions::validate() const {
  Problems p;
  p.require(resolution_m >= 0.002 && resolution_m <= 0.5, "resolution_m",
            "must be in [0.002, 0.5] m (got " + format_number(resolution_m) + ")");
  p.nested("pool", pool.validate());
  return p.take();
}

struct EnvironmentMap::Impl {
  explicit Impl(double res) : tree(res) {}
  octomap::OcTree tree;
};

EnvironmentMap::EnvironmentMap(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

namespace {

// Marks the leaves of an axis-aligned rectangle (one coordinate fixed) as occupied.
void fill_plane(octomap::OcTree& tree, int fixed_axis, double fixed, const Eigen::Vector2d& lo,
                const Eigen::Vector2d& hi, double step) {
  const int a = (fixed_axis + 1) % 3;
  const int b = (fixed_axis + 2) % 3;
  const double la = lo[0], ha = hi[0], lb = lo[1], hb = hi[1];
  for (double u = la; u <= ha + 1e-9; u += step) {
    for (double w = lb; w <= hb + 1e-9; w += step) {
      Eigen::Vector3d p;
      p[fixed_axis] = fixed;
      p[a] = u;
      p[b] = w;
      tree.updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())),
                      true, true);
    }
  }
}

}  // namespace

EnvironmentMap EnvironmentMap::from_pool(const EnvironmentMapOptions& o) {
  const auto problems = o.validate();
  if (!problems.empty()) {
    std::vector<std::string> lines;
    for (const auto& p : problems) lines.push_back("environment_map." + p.to_string());
    throw ConfigError(lines);
  }
  auto impl = std::make_shared<Impl>(o.resolution_m);
  auto& tree = impl->tree;
  const PoolGeometry& g = o.pool;
  const double s = o.resolution_m * 0.5;  // half a voxel: no gaps between samples
  // Surfaces sit half a voxel outside the water volume, so a voxel centre inside it stays free.
  const double h = o.resolution_m * 0.5;
  // Axis order for fill_plane: fixed axis, then the two others in cyclic order (a, b).
  fill_plane(tree, 2, -h, {-h, -h}, {g.size_x_m + h, g.size_y_m + h}, s);                      // floor: (x, y)
  fill_plane(tree, 0, -h, {-h, -h}, {g.size_y_m + h, g.wall_height_m}, s);                   // x = 0: (y, z)
  fill_plane(tree, 0, g.size_x_m + h, {-h, -h}, {g.size_y_m + h, g.wall_height_m}, s);       // x = max
  fill_plane(tree, 1, -h, {-h, -h}, {g.wall_height_m, g.size_x_m + h}, s);                   // y = 0: (z, x)
  fill_plane(tree, 1, g.size_y_m + h, {-h, -h}, {g.wall_height_m, g.size_x_m + h}, s);       // y = max
  if (o.include_surface) fill_plane(tree, 2, g.water_depth_m + h, {-h, -h}, {g.size_x_m + h, g.size_y_m + h}, s);
  tree.updateInnerOccupancy();
  return EnvironmentMap(std::move(impl));
}

EnvironmentMap EnvironmentMap::from_points(const std::vector<Eigen::Vector3d>& points, double resolution_m) {
  if (points.empty()) throw std::invalid_argument("EnvironmentMap::from_points: no points");
  if (!(resolution_m > 0)) throw std::invalid_argument("EnvironmentMap::from_points: resolution must be > 0");
  auto impl = std::make_shared<Impl>(resolution_m);
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    impl->tree.updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())),
                          true, true);
  }
  impl->tree.updateInnerOccupancy();
  return EnvironmentMap(std::move(impl));
}

double EnvironmentMap::resolution_m() const { return impl_->tree.getResolution(); }

bool EnvironmentMap::occupied(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return false;
  const octomap::OcTreeNode* n =
      impl_->tree.search(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  return n != nullptr && impl_->tree.isNodeOccupied(n);
}

bool EnvironmentMap::near_occupied(const Eigen::Vector3d& p, double radius_m) const {
  if (!p.allFinite()) return false;
  const double res = resolution_m();
  const int k = static_cast<int>(std::ceil(radius_m / res));
  for (int i = -k; i <= k; ++i)
    for (int j = -k; j <= k; ++j)
      for (int l = -k; l <= k; ++l) {
        const Eigen::Vector3d d(i * res, j * res, l * res);
        if (d.norm() > radius_m + 0.5 * res) continue;
        if (occupied(p + d)) return true;
      }
  return false;
}

std::optional<double> EnvironmentMap::cast_ray(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                               double max_range_m) const {
  if (!origin.allFinite() || !dir.allFinite() || dir.norm() < 1e-12 || !(max_range_m > 0)) return std::nullopt;
  const Eigen::Vector3d u = dir.normalized();
  octomap::point3d end;
  const bool hit = impl_->tree.castRay(
      octomap::point3d(static_cast<float>(origin.x()), static_cast<float>(origin.y()), static_cast<float>(origin.z())),
      octomap::point3d(static_cast<float>(u.x()), static_cast<float>(u.y()), static_cast<float>(u.z())), end,
      /*ignoreUnknownCells=*/true, max_range_m);
  if (!hit) return std::nullopt;
  // castRay returns the centre of the hit voxel; the distance to its near face is what an echo
  // or a depth measurement sees. Project the voxel centre on the ray and step back half a voxel
  // along the dominant axis of the ray.
  const Eigen::Vector3d c(end.x(), end.y(), end.z());
  const double along = (c - origin).dot(u);
  const double back = 0.5 * resolution_m() / std::max(1e-6, u.cwiseAbs().maxCoeff());
  const double t = std::max(0.0, along - back);
  if (t > max_range_m) return std::nullopt;
  return t;
}

std::size_t EnvironmentMap::occupied_leaf_count() const {
  std::size_t n = 0;
  for (auto it = impl_->tree.begin_leafs(), end = impl_->tree.end_leafs(); it != end; ++it)
    if (impl_->tree.isNodeOccupied(*it)) ++n;
  return n;
}

void EnvironmentMap::write_binary(const std::string& path) const {
  // octomap writes in place; write beside and rename so a failure leaves nothing half-written.
  const std::string tmp = path + ".partial";
  if (!const_cast<octomap::OcTree&>(impl_->tree).writeBinary(tmp))
    throw DataError("cannot write the environment map to " + tmp);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw DataError("cannot rename " + tmp + " to " + path);
}

}  // namespace trifuse::geometry
