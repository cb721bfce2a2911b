// find_post_pair (private to the geometry layer): the leader's mount, two vertical posts either
// side of the hull that rise above it and turn with it, seen as foreground points well above the
// leader's depth. Their horizontal positions give the heading without the hull's flank, which is
// a uniform white surface stereo matching cannot see: the line from the left post to the right
// one is perpendicular to the hull's axis.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "trifuse/geometry/stereo_triangulation.hpp"

namespace trifuse::geometry {

/// The two posts' horizontal positions (world x, y) [m] and the angle of the line between them.
struct PostPair {
  Eigen::Vector2d left_world_m = Eigen::Vector2d::Zero();   ///< the post at the smaller lateral coordinate
  Eigen::Vector2d right_world_m = Eigen::Vector2d::Zero();
  double angle_rad = 0;  ///< atan2 of (right - left) in the camera's (lateral, depth) frame: 0 when both are at one depth
  int points = 0;        ///< points in the two posts together
};

/// Groups `high_world_m` (world points above the hull) across the line of sight and returns the
/// pair of posts that straddles `hull_centroid_world_m`, or nothing. `lateral_world` and
/// `depth_world` are the camera's horizontal axes in the world's xy plane (unit vectors).
std::optional<PostPair> find_post_pair(const std::vector<Eigen::Vector3f>& high_world_m,
                                       const Eigen::Vector2d& hull_centroid_world_m,
                                       const Eigen::Vector2d& lateral_world, const Eigen::Vector2d& depth_world,
                                       const PostSearchOptions& options);

}  // namespace trifuse::geometry
