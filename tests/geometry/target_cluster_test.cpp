// find_target_cluster: the hull is chosen over a larger cluster that is the foot of a frame post
// (most of its points beneath foreground above the hull), and the test can be turned off.
#include "geometry/target_cluster.hpp"

#include <gtest/gtest.h>

namespace trifuse::geometry {
namespace {

// A left camera at the world origin looking along +y, x to the right, image y down (world -z).
StereoGeometry camera() {
  StereoGeometry g;
  g.size = cv::Size(320, 240);
  g.focal_px = 200, g.cx_px = 160, g.cy_px = 120, g.baseline_m = 0.06;
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitX();
  R.col(1) = -Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitY();
  g.T_world_rect.linear() = R;
  return g;
}

// A solid block of points on a 1 cm grid, x in [x0, x0 + w], y in [0.9, 1.0], z in [0, h].
void add_block(std::vector<Eigen::Vector4f>& pts, double x0, double w, double h) {
  for (double x = x0; x <= x0 + w + 1e-9; x += 0.01)
    for (double y = 0.9; y <= 1.0 + 1e-9; y += 0.01)
      for (double z = 0.0; z <= h + 1e-9; z += 0.01) pts.emplace_back(x, y, z, 128.0f);
}

struct Scene {
  std::vector<Eigen::Vector4f> points;
  Scene() {
    add_block(points, -0.05, 0.10, 0.08);  // the hull: 10 cm wide, 8 cm tall
    add_block(points, 0.30, 0.06, 0.20);   // a post's foot, smeared by matching to 6 cm: more points
  }
};

const UnderPost kPostAtRight = [](const Eigen::Vector3d& p) { return p.x() > 0.2; };

TEST(TargetCluster, AClusterMostlyBeneathAPostIsNotTheHull) {
  const Scene s;
  const StereoClusterOptions o;
  const ClusterSearch without = find_target_cluster(s.points, camera(), o);
  ASSERT_TRUE(without.cluster);
  EXPECT_GT(without.cluster->centroid_world_m.x(), 0.2) << "the larger cluster wins when nothing marks posts";
  const ClusterSearch with = find_target_cluster(s.points, camera(), o, kPostAtRight);
  ASSERT_TRUE(with.cluster) << with.reason;
  EXPECT_NEAR(with.cluster->centroid_world_m.x(), 0.0, 0.01);
  EXPECT_EQ(with.clusters, 2);
}

TEST(TargetCluster, AHullWithPostsOverPartOfItIsKeptAndAShareOfOneTurnsTheTestOff) {
  std::vector<Eigen::Vector4f> hull;
  add_block(hull, -0.05, 0.10, 0.08);
  const UnderPost left_half = [](const Eigen::Vector3d& p) { return p.x() < 0.0; };
  const StereoClusterOptions o;
  EXPECT_TRUE(find_target_cluster(hull, camera(), o, left_half).cluster) << "half beneath posts: still the hull";
  const UnderPost everywhere = [](const Eigen::Vector3d&) { return true; };
  const ClusterSearch post_only = find_target_cluster(hull, camera(), o, everywhere);
  EXPECT_FALSE(post_only.cluster);
  EXPECT_NE(post_only.reason.find("frame post"), std::string::npos) << post_only.reason;
  StereoClusterOptions off = o;
  off.max_under_post_share = 1.0;
  EXPECT_TRUE(find_target_cluster(hull, camera(), off, everywhere).cluster);
}

TEST(TargetCluster, TheShareIsValidated) {
  StereoClusterOptions o;
  o.max_under_post_share = 0.0;
  const auto p = o.validate();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "max_under_post_share");
}

}  // namespace
}  // namespace trifuse::geometry
