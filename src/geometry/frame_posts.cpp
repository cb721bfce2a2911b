#include "frame_posts.hpp"

#include <algorithm>
#include <cmath>

namespace trifuse::geometry {
namespace {

struct Post {
  double lateral_m = 0;  // median lateral coordinate about the hull centroid
  double depth_m = 0;    // median depth coordinate about the hull centroid
  int points = 0;
};

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Runs of points whose sorted lateral coordinates are within gap_m of the previous one.
std::vector<Post> group_posts(std::vector<Eigen::Vector2d> ld, const PostSearchOptions& o) {
  std::sort(ld.begin(), ld.end(), [](const auto& a, const auto& b) { return a.x() < b.x(); });
  std::vector<Post> posts;
  std::size_t start = 0;
  for (std::size_t i = 1; i <= ld.size(); ++i) {
    if (i < ld.size() && ld[i].x() - ld[i - 1].x() <= o.gap_m) continue;
    if (static_cast<int>(i - start) >= o.min_points) {
      std::vector<double> lat, dep;
      for (std::size_t k = start; k < i; ++k) lat.push_back(ld[k].x()), dep.push_back(ld[k].y());
      posts.push_back({median(lat), median(dep), static_cast<int>(i - start)});
    }
    start = i;
  }
  return posts;
}

}  // namespace

std::optional<PostPair> find_post_pair(const std::vector<Eigen::Vector3f>& high, const Eigen::Vector2d& centroid,
                                       const Eigen::Vector2d& lateral_world, const Eigen::Vector2d& depth_world,
                                       const PostSearchOptions& o) {
  std::vector<Eigen::Vector2d> ld;
  ld.reserve(high.size());
  for (const auto& p : high) {
    const Eigen::Vector2d d = p.head<2>().cast<double>() - centroid;
    if (d.norm() <= o.max_offset_m) ld.emplace_back(d.dot(lateral_world), d.dot(depth_world));
  }
  if (static_cast<int>(ld.size()) < 2 * o.min_points) return std::nullopt;
  const std::vector<Post> posts = group_posts(std::move(ld), o);
  // The nearest post on either side of the centroid, among pairs of an admissible separation.
  std::optional<PostPair> best;
  double best_span = 0;
  for (const auto& a : posts)
    for (const auto& b : posts) {
      if (!(a.lateral_m < 0 && b.lateral_m > 0)) continue;
      const Eigen::Vector2d ab(b.lateral_m - a.lateral_m, b.depth_m - a.depth_m);
      const double sep = ab.norm();
      if (sep < o.min_separation_m || sep > o.max_separation_m) continue;
      const double span = b.lateral_m - a.lateral_m;
      if (best && span >= best_span) continue;
      PostPair pair;
      pair.left_world_m = centroid + a.lateral_m * lateral_world + a.depth_m * depth_world;
      pair.right_world_m = centroid + b.lateral_m * lateral_world + b.depth_m * depth_world;
      pair.angle_rad = std::atan2(ab.y(), ab.x());
      pair.points = a.points + b.points;
      best = pair;
      best_span = span;
    }
  return best;
}

}  // namespace trifuse::geometry
