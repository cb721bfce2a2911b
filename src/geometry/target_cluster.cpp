#include "target_cluster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

namespace trifuse::geometry {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZI>;

Cloud::Ptr to_cloud(const std::vector<Eigen::Vector4f>& points) {
  auto cloud = std::make_shared<Cloud>();
  cloud->reserve(points.size());
  for (const auto& p : points) {
    pcl::PointXYZI q;
    q.x = p.x(), q.y = p.y(), q.z = p.z(), q.intensity = p.w();
    cloud->push_back(q);
  }
  return cloud;
}

Cloud::Ptr voxel_and_denoise(const Cloud::Ptr& in, const StereoClusterOptions& o) {
  auto voxels = std::make_shared<Cloud>();
  pcl::VoxelGrid<pcl::PointXYZI> grid;
  grid.setInputCloud(in);
  const float leaf = static_cast<float>(o.voxel_leaf_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*voxels);
  if (static_cast<int>(voxels->size()) <= o.outlier_mean_k) return voxels;
  auto kept = std::make_shared<Cloud>();
  pcl::StatisticalOutlierRemoval<pcl::PointXYZI> sor;
  sor.setInputCloud(voxels);
  sor.setMeanK(o.outlier_mean_k);
  sor.setStddevMulThresh(o.outlier_stddev_mult);
  sor.filter(*kept);
  return kept;
}

// The summary of one cluster as the rectified left camera sees it.
ClusterMeasurement measure(const Cloud& cloud, const pcl::PointIndices& idx, const StereoGeometry& g) {
  ClusterMeasurement m;
  m.points = static_cast<int>(idx.indices.size());
  m.focal_px = g.focal_px;
  m.baseline_m = g.baseline_m;
  const Eigen::Isometry3d T_rect_world = g.T_world_rect.inverse();
  Eigen::Vector3d sum_w = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> cam;
  cam.reserve(idx.indices.size());
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  double umin = zmin, umax = -zmin;
  for (int i : idx.indices) {
    const Eigen::Vector3d pw(cloud[i].x, cloud[i].y, cloud[i].z);
    m.points_world_m.emplace_back(cloud[i].x, cloud[i].y, cloud[i].z, cloud[i].intensity);
    sum_w += pw;
    zmin = std::min(zmin, pw.z());
    zmax = std::max(zmax, pw.z());
    const Eigen::Vector3d pc = T_rect_world * pw;
    cam.push_back(pc);
    const double u = g.cx_px + g.focal_px * pc.x() / pc.z();
    umin = std::min(umin, u);
    umax = std::max(umax, u);
  }
  m.centroid_world_m = sum_w / m.points;
  m.height_m = zmax - zmin;
  // Horizontal camera axes in the world: camera x and z projected on the xy plane.
  const Eigen::Matrix3d Rwc = g.T_world_rect.linear();
  m.lateral_world = Rwc.col(0).head<2>().normalized();
  m.depth_world = Rwc.col(2).head<2>().normalized();
  std::vector<Eigen::Vector2d> ld;
  ld.reserve(cam.size());
  for (int k = 0; k < m.points; ++k) {
    const Eigen::Vector2d d = (Eigen::Vector3d(cloud[idx.indices[k]].x, cloud[idx.indices[k]].y, 0) -
                               Eigen::Vector3d(m.centroid_world_m.x(), m.centroid_world_m.y(), 0))
                                  .head<2>();
    ld.emplace_back(d.dot(m.lateral_world), d.dot(m.depth_world));
  }
  double lmin = std::numeric_limits<double>::infinity(), lmax = -lmin;
  for (const auto& p : ld) {
    m.cov_lat_depth_m2 += p * p.transpose();
    lmin = std::min(lmin, p.x());
    lmax = std::max(lmax, p.x());
  }
  m.cov_lat_depth_m2 /= std::max(1, m.points - 1);
  double m3 = 0;
  for (const auto& p : ld) m3 += p.x() * p.x() * p.x();
  const double sd = std::sqrt(std::max(1e-12, m.cov_lat_depth_m2(0, 0)));
  m.lateral_skew = m3 / std::max(1, m.points) / (sd * sd * sd);
  m.lateral_min_m = lmin;
  m.lateral_max_m = lmax;
  m.depth_m = (T_rect_world * m.centroid_world_m).z();
  const double border = 2.0;
  m.touches_left = umin < border;
  m.touches_right = umax > g.size.width - 1 - border;
  return m;
}

double under_post_share(const ClusterMeasurement& m, const UnderPost& under_post) {
  int under = 0;
  for (const auto& p : m.points_world_m) under += under_post(p.head<3>().cast<double>()) ? 1 : 0;
  return m.points_world_m.empty() ? 0.0 : static_cast<double>(under) / static_cast<double>(m.points_world_m.size());
}

// Why the cluster `m` cannot be the hull, or "" when it can.
std::string why_not_the_hull(const ClusterMeasurement& m, const StereoClusterOptions& o, const UnderPost& under_post) {
  const double width = m.lateral_max_m - m.lateral_min_m;
  if (width < o.min_width_m) return "narrower than " + format_number(o.min_width_m) + " m (a frame post?)";
  if (width > o.max_width_m) return "wider than " + format_number(o.max_width_m) + " m";
  if (m.height_m < o.min_height_m) return "flatter than " + format_number(o.min_height_m) + " m";
  if (under_post && o.max_under_post_share < 1.0 && under_post_share(m, under_post) > o.max_under_post_share)
    return "beneath foreground above the hull, more than " + format_number(o.max_under_post_share) +
           " of it (a frame post)";
  return "";
}

}  // namespace

ClusterSearch find_target_cluster(const std::vector<Eigen::Vector4f>& points, const StereoGeometry& g,
                                  const StereoClusterOptions& o, const UnderPost& under_post) {
  ClusterSearch out;
  if (static_cast<int>(points.size()) < o.min_cluster_points) {
    out.reason = "no target: too few foreground points";
    return out;
  }
  const Cloud::Ptr cloud = voxel_and_denoise(to_cloud(points), o);
  if (static_cast<int>(cloud->size()) < o.min_cluster_points) {
    out.reason = "no target: too few points after filtering";
    return out;
  }
  // The clustering tolerance grows with the stereo depth noise at the cloud's median depth.
  const Eigen::Isometry3f T_rect_world = g.T_world_rect.inverse().cast<float>();
  std::vector<float> depths;
  depths.reserve(cloud->size());
  for (const auto& p : *cloud) depths.push_back((T_rect_world * p.getVector3fMap()).z());
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  const double z_med = depths[depths.size() / 2];
  const double tol = std::max(o.cluster_tolerance_m + o.tolerance_per_m2 * z_med * z_med, 1.5 * o.voxel_leaf_m);

  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZI>>();
  tree->setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZI> ec;
  ec.setClusterTolerance(tol);
  ec.setMinClusterSize(o.min_cluster_points);
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  ec.extract(clusters);
  out.clusters = static_cast<int>(clusters.size());
  out.tolerance_m = tol;
  if (clusters.empty()) {
    out.reason = "no target: no cluster of " + std::to_string(o.min_cluster_points) + " points";
    return out;
  }
  int best_points = 0;
  std::map<std::string, int> rejected;  // why, and how many clusters for that reason
  for (const auto& c : clusters) {
    ClusterMeasurement m = measure(*cloud, c, g);
    out.candidates.push_back(m);
    if (std::string why = why_not_the_hull(m, o, under_post); !why.empty()) {
      ++rejected[why];
      continue;
    }
    if (m.points > best_points) {
      best_points = m.points;
      out.cluster = m;
    }
  }
  if (!out.cluster) {
    out.reason = "no target: every cluster rejected:";
    const char* sep = " ";
    for (const auto& [why, n] : rejected) out.reason += sep + std::to_string(n) + " " + why, sep = "; ";
  }
  return out;
}

}  // namespace trifuse::geometry
