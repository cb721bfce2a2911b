// EnvironmentMap: the estimators' own occupancy model of the pool.
#include <gtest/gtest.h>

#include "trifuse/core/error.hpp"
#include "trifuse/geometry/environment_map.hpp"

namespace trifuse::geometry {
namespace {

EnvironmentMap pool_map(bool surface = true) {
  EnvironmentMapOptions o;
  o.include_surface = surface;
  return EnvironmentMap::from_pool(o);
}

TEST(EnvironmentMap, RayFromTheHeadReachesTheEndWall) {
  const auto map = pool_map();
  // Head at (1.0, 0.5, 0.25) looking +y: the end wall is 3.5 m ahead.
  const auto r = map.cast_ray({1.0, 0.5, 0.25}, {0.0, 1.0, 0.0}, 5.0);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, 3.5, 0.02);
  // Toward the side wall at 15 deg: x hits 2.0 after 1.0 / sin(15 deg) = 3.86 m, beyond the
  // end wall (3.5 / cos(15 deg) = 3.62 m): the end wall comes first.
  const double a = 15.0 * M_PI / 180.0;
  const auto s = map.cast_ray({1.0, 0.5, 0.25}, {std::sin(a), std::cos(a), 0.0}, 5.0);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(*s, 3.5 / std::cos(a), 0.03);
}

TEST(EnvironmentMap, SurfaceIsAnObstacleOnlyWhenAsked) {
  const Eigen::Vector3d up(0.0, 0.0, 1.0);
  const auto with = pool_map(true).cast_ray({1.0, 2.0, 0.25}, up, 2.0);
  ASSERT_TRUE(with.has_value());
  EXPECT_NEAR(*with, 0.25, 0.02);
  const auto without = pool_map(false).cast_ray({1.0, 2.0, 0.25}, up, 2.0);
  EXPECT_FALSE(without.has_value());
}

TEST(EnvironmentMap, OccupancyAndNeighbourhood) {
  const auto map = pool_map();
  EXPECT_TRUE(map.occupied({1.0, 2.0, -0.005}));   // floor
  EXPECT_FALSE(map.occupied({1.0, 2.0, 0.25}));    // open water
  EXPECT_TRUE(map.near_occupied({1.0, 2.0, 0.03}, 0.05));
  EXPECT_FALSE(map.near_occupied({1.0, 2.0, 0.25}, 0.05));
  EXPECT_FALSE(map.occupied({std::nan(""), 0.0, 0.0}));
  EXPECT_GT(map.occupied_leaf_count(), 1000u);
}

TEST(EnvironmentMap, RayThatLeavesTheRangeFindsNothing) {
  const auto map = pool_map();
  EXPECT_FALSE(map.cast_ray({1.0, 0.5, 0.25}, {0.0, 1.0, 0.0}, 3.0).has_value());
  EXPECT_FALSE(map.cast_ray({1.0, 0.5, 0.25}, {0.0, 0.0, 0.0}, 3.0).has_value());
}

TEST(EnvironmentMap, FromPointsMarksTheirVoxels) {
  const auto map = EnvironmentMap::from_points({{0.5, 0.5, 0.5}, {1.0, 1.0, 1.0}}, 0.05);
  EXPECT_TRUE(map.occupied({0.5, 0.5, 0.5}));
  EXPECT_FALSE(map.occupied({0.7, 0.5, 0.5}));
  EXPECT_THROW(EnvironmentMap::from_points({}, 0.05), std::invalid_argument);
}

TEST(EnvironmentMap, InvalidOptionsListEveryProblem) {
  EnvironmentMapOptions o;
  o.resolution_m = -1;
  o.pool.size_x_m = 0;
  o.pool.water_depth_m = 2.0;
  const auto problems = o.validate();
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0].key, "resolution_m");
  EXPECT_EQ(problems[1].key, "pool.size_x_m");
  EXPECT_EQ(problems[2].key, "pool.water_depth_m");
  EXPECT_THROW(EnvironmentMap::from_pool(o), ConfigError);
}

}  // namespace
}  // namespace trifuse::geometry
