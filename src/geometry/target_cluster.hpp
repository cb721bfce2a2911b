// find_target_cluster (private to the geometry layer): from the foreground points of one stereo
// pair to the cluster that is the leader's hull. PCL voxel grid, statistical outlier removal,
// Euclidean clustering, then the choice: wide enough not to be a frame post, narrow enough to
// be the hull, the most points among those.
#pragma once

#include <functional>

#include <string>
#include <vector>

#include <Eigen/Core>

#include "stereo_pipeline.hpp"

namespace trifuse::geometry {

/// The outcome of clustering: the measurement of the chosen cluster, or why there is none.
struct ClusterSearch {
  std::optional<ClusterMeasurement> cluster;
  std::string reason;
  int clusters = 0;  ///< clusters of at least min_cluster_points
  std::vector<ClusterMeasurement> candidates;  ///< every cluster measured (for diagnostics)
  double tolerance_m = 0;                      ///< the clustering tolerance used
};

/// Tells whether a world point [m] lies beneath foreground above the hull (a frame post).
using UnderPost = std::function<bool(const Eigen::Vector3d& point_world_m)>;

/// Clusters `points` (the foreground, already cropped: world x, y, z [m] and the left image's grey
/// level) and summarises the target cluster. `g` gives the camera (to measure depth, lateral
/// extent and image borders); `under_post`, when given, rejects clusters that are mostly beneath
/// a post (options.max_under_post_share).
ClusterSearch find_target_cluster(const std::vector<Eigen::Vector4f>& points, const StereoGeometry& g,
                                  const StereoClusterOptions& options, const UnderPost& under_post = {});

}  // namespace trifuse::geometry
