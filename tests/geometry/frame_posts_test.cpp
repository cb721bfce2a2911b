// find_post_pair on synthetic post points, and the direction model it feeds (post angle per
// action, calibrated on samples).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/frame_posts.hpp"
#include "geometry/stereo_calibration.hpp"

namespace trifuse::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Eigen::Vector2d kLateral = Eigen::Vector2d::UnitX();  // camera looking along world +y
const Eigen::Vector2d kDepth = Eigen::Vector2d::UnitY();

// Two vertical posts `half_span_m` either side of `centre` on the line perpendicular to a hull at
// `heading_rad` (from +y toward -x), with a deterministic depth scatter of `depth_noise_m`.
std::vector<Eigen::Vector3f> posts_at(const Eigen::Vector2d& centre, double heading_rad, double half_span_m,
                                      double depth_noise_m, bool both = true) {
  const Eigen::Vector2d across(std::cos(heading_rad), std::sin(heading_rad));  // perpendicular to the axis
  std::vector<Eigen::Vector3f> pts;
  for (int side : {-1, 1}) {
    if (!both && side > 0) continue;
    const Eigen::Vector2d base = centre + side * half_span_m * across;
    for (int i = 0; i < 20; ++i) {
      const double z = 0.33 + 0.01 * i;
      const double noise = depth_noise_m * std::sin(2.1 * i + side);
      pts.emplace_back(static_cast<float>(base.x() + 0.004 * std::cos(1.3 * i)), static_cast<float>(base.y() + noise),
                       static_cast<float>(z));
    }
  }
  return pts;
}

TEST(FramePosts, ThePairAngleIsTheHeading) {
  const Eigen::Vector2d centre(1.0, 1.7);
  for (double heading_deg : {-45.0, 0.0, 45.0, 30.0}) {
    const double h = heading_deg * kPi / 180;
    const auto pair = find_post_pair(posts_at(centre, h, 0.15, 0.01), centre, kLateral, kDepth, PostSearchOptions{});
    ASSERT_TRUE(pair) << heading_deg;
    EXPECT_NEAR(pair->angle_rad, h, 0.05) << heading_deg;
    EXPECT_LT(pair->left_world_m.x(), pair->right_world_m.x());
    EXPECT_NEAR((pair->right_world_m - pair->left_world_m).norm(), 0.30, 0.02);
    EXPECT_EQ(pair->points, 40);
  }
}

TEST(FramePosts, NoPairFromOnePostOrAnImplausibleSpan) {
  const Eigen::Vector2d centre(1.0, 1.7);
  EXPECT_FALSE(find_post_pair(posts_at(centre, 0.0, 0.15, 0.01, false), centre, kLateral, kDepth, PostSearchOptions{}));
  PostSearchOptions narrow;
  narrow.max_separation_m = 0.2;  // the posts are 0.3 m apart
  EXPECT_FALSE(find_post_pair(posts_at(centre, 0.0, 0.15, 0.01), centre, kLateral, kDepth, narrow));
  // Both posts on one side of the hull's centroid: not a pair that straddles it.
  const Eigen::Vector2d beside(0.7, 1.7);
  EXPECT_FALSE(find_post_pair(posts_at(centre, 0.0, 0.15, 0.01), beside, kLateral, kDepth, PostSearchOptions{}));
}

// Samples whose post angles scatter about +-45 deg and 0 per action: the calibration learns the
// means and the posterior classifies them; without posts the shape model is used.
TEST(FramePosts, CalibrationLearnsThePostAnglePerAction) {
  std::vector<CalibrationSample> samples;
  const double truth_deg[3] = {40.0, 3.0, -47.0};  // L, S, R as a biased mount would read
  for (int i = 0; i < 240; ++i) {
    CalibrationSample s;
    const int k = i % 3;
    s.truth.direction = static_cast<Direction>(k);
    s.cluster.depth_m = 1.2;
    s.cluster.focal_px = 213.28;
    s.cluster.baseline_m = 0.06;
    s.cluster.lateral_min_m = -0.05;
    s.cluster.lateral_max_m = 0.05;
    s.cluster.cov_lat_depth_m2 << 0.002, 0.0, 0.0, 0.001;
    s.cluster.centroid_world_m = Eigen::Vector3d(1.0, 1.7, 0.25);
    s.truth.x_m = 1.0 + 0.01 * std::sin(1.7 * i);
    s.truth.y_m = 1.7 + 0.01 * std::cos(2.3 * i);
    PostPair p;
    p.angle_rad = (truth_deg[k] + 6.0 * std::sin(0.9 * i)) * kPi / 180;
    s.cluster.posts = p;
    samples.push_back(s);
  }
  const StereoCalibration c = calibrate_stereo(samples, StereoErrorModelOptions{});
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(c.post_angle_mean_rad[k] * 180 / kPi, truth_deg[k], 2.0) << k;
    EXPECT_GT(c.post_angle_sd_rad[k], 0.03);
    EXPECT_LT(c.post_angle_sd_rad[k], 0.2);
  }
  int right = 0;
  for (const auto& s : samples) {
    const Estimate e = estimate_from_cluster(s.cluster, c);
    right += e.direction() == s.truth.direction;
    ASSERT_TRUE(e.heading_rad);
    EXPECT_DOUBLE_EQ(*e.heading_rad, s.cluster.posts->angle_rad);
  }
  EXPECT_EQ(right, 240);
  // A wrong pair (an angle no action explains) leaves the posterior undecided, not confident.
  const auto p = post_direction_posterior(1.5, c);
  for (double x : p) EXPECT_LT(x, 0.9);
}

}  // namespace
}  // namespace trifuse::geometry
