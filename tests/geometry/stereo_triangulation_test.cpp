// stereo_triangulation on synthetic stereo pairs rendered here: a textured box face at a known
// depth in front of a textured far plane, each eye ray-traced with the rig's pinhole model.
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "geometry/stereo_calibration.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/geometry/stereo_triangulation.hpp"

namespace trifuse::geometry {
namespace {

// The rig of the quick dataset: 320 x 240, f = 213.28 px, 60 mm baseline, head at (1, 0.5, 0.25).
SensorRig test_rig() {
  SensorRig rig = SensorRig::paper_default();
  rig.T_world_head.translation_m = {1.0, 0.5, 0.25};
  rig.camera.intrinsics = PinholeIntrinsics{};
  rig.camera.intrinsics.fx_px = rig.camera.intrinsics.fy_px = 213.28;
  rig.camera.T_head_left.translation_m = {-0.03, 0.0, 0.07};
  rig.camera.T_head_right.translation_m = {0.03, 0.0, 0.07};
  return rig;
}

// A smooth deterministic texture: value noise over cells of `cell` metres.
double hash01(std::int64_t i, std::int64_t j, std::uint64_t seed) {
  std::uint64_t h = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full ^ seed;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return static_cast<double>(h & 0xFFFF) / 65535.0;
}
double texture(double a, double b, double cell, std::uint64_t seed) {
  const double x = a / cell, y = b / cell;
  const auto i = static_cast<std::int64_t>(std::floor(x)), j = static_cast<std::int64_t>(std::floor(y));
  const double fx = x - i, fy = y - j;
  const double top = (1 - fx) * hash01(i, j, seed) + fx * hash01(i + 1, j, seed);
  const double bot = (1 - fx) * hash01(i, j + 1, seed) + fx * hash01(i + 1, j + 1, seed);
  return (1 - fy) * top + fy * bot;
}

struct Box {
  bool present = true;
  double x_world_m = 1.0;   ///< centre of the face, world x
  double depth_m = 0.9;     ///< face distance ahead of the cameras (world y - camera y)
  double width_m = 0.12;
  double z_lo_m = 0.20, z_hi_m = 0.30;  ///< world z extent
};

// One eye at world x offset `eye_x` (the cameras look along +y, optical y = -world z).
cv::Mat render(const SensorRig& rig, const Box& box, double eye_x, int w, int h) {
  const PinholeIntrinsics k = rig.camera.intrinsics.scaled_to(w, h);
  const double cam_z = rig.T_world_head.translation_m.z() + 0.07;
  const double far_m = 3.0;
  cv::Mat img(h, w, CV_8UC3);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double rx = (u - k.cx_px) / k.fx_px, ry = (v - k.cy_px) / k.fy_px;  // per metre of depth
      double g;
      const double bx = eye_x + rx * box.depth_m, bz = cam_z - ry * box.depth_m;
      if (box.present && std::abs(bx - box.x_world_m) <= box.width_m / 2 && bz >= box.z_lo_m && bz <= box.z_hi_m)
        g = 40 + 180 * texture(bx, bz, 0.006, 1);
      else
        g = 60 + 150 * texture(eye_x + rx * far_m, cam_z - ry * far_m, 0.03, 2);
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<uchar>(g), cv::saturate_cast<uchar>(g),
                                         cv::saturate_cast<uchar>(g));
    }
  return img;
}

Observation pair(const SensorRig& rig, const Box& box, int w = 320, int h = 240) {
  Observation obs;
  obs.stereo = StereoImages{render(rig, box, 0.97, w, h), render(rig, box, 1.03, w, h)};
  return obs;
}

// A pool whose end wall stands behind the far plane, so the background is everything at 3 m.
StereoTriangulationOptions test_options() {
  StereoTriangulationOptions o;
  o.foreground.environment.pool.size_y_m = 3.6;
  return o;
}

TEST(StereoTriangulation, RecoversTheDepthOfATexturedBoxWithinTheErrorModel) {
  const SensorRig rig = test_rig();
  StereoTriangulation est("stereo", test_options(), rig);
  const Box box;
  const Estimate e = est.estimate(pair(rig, box));
  ASSERT_TRUE(e.valid) << e.invalid_reason;
  // Uncalibrated: the position is the visible face's centroid, which is the face itself.
  const Eigen::Vector2d truth(box.x_world_m, 0.5 + box.depth_m);
  const Eigen::Vector2d err = e.position_world_m - truth;
  // The stereo error model at this depth: depth sd z^2 sigma_d / (f B), lateral z sigma_px / f.
  const double f = 213.28, B = 0.06, z = box.depth_m;
  const StereoErrorModelOptions m;
  const double sd_depth = std::hypot(z * z * m.disparity_sigma_px / (f * B), m.model_sigma_m);
  const double sd_lat = std::hypot(z * m.lateral_sigma_px / f, m.model_sigma_m);
  EXPECT_LT(std::abs(err.y()), 3 * sd_depth) << "depth error " << err.y();
  EXPECT_LT(std::abs(err.x()), 3 * sd_lat) << "lateral error " << err.x();
  // Much tighter than the bound in fact: the face is flat and fully textured.
  EXPECT_LT(err.norm(), 0.02);
  // The covariance is the error model at the measured depth (within 5 % of the true one's).
  EXPECT_NEAR(e.covariance_m2(1, 1), sd_depth * sd_depth, 0.05 * sd_depth * sd_depth);
  EXPECT_NEAR(e.covariance_m2(0, 0), sd_lat * sd_lat, 0.05 * sd_lat * sd_lat);
  EXPECT_NEAR(e.direction_prob[0] + e.direction_prob[1] + e.direction_prob[2], 1.0, 1e-12);
  EXPECT_NEAR(e.d, 0.5 * e.direction_prob[1] + e.direction_prob[2], 1e-12);
}

TEST(StereoTriangulation, DepthFollowsTheBoxAndLargerImagesScaleTheIntrinsics) {
  const SensorRig rig = test_rig();
  StereoTriangulation est("stereo", test_options(), rig);
  for (double depth : {0.5, 1.3}) {
    Box box;
    box.depth_m = depth;
    box.x_world_m = 1.05;
    for (int w : {320, 640}) {
      const Estimate e = est.estimate(pair(rig, box, w, w * 3 / 4));
      ASSERT_TRUE(e.valid) << "depth " << depth << " width " << w << ": " << e.invalid_reason;
      const Eigen::Vector2d err = e.position_world_m - Eigen::Vector2d(box.x_world_m, 0.5 + depth);
      EXPECT_LT(err.dot(e.covariance_m2.inverse() * err), 9.21) << "depth " << depth << " width " << w;
      EXPECT_LT(std::abs(err.y()), 0.03 * depth * depth + 0.01) << "depth " << depth << " width " << w;
    }
  }
}

TEST(StereoTriangulation, AnEmptySceneIsInvalidWithAReason) {
  const SensorRig rig = test_rig();
  StereoTriangulation est("stereo", test_options(), rig);
  Box none;
  none.present = false;
  const Estimate e = est.estimate(pair(rig, none));
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.invalid_reason.find("no target"), std::string::npos) << e.invalid_reason;
}

TEST(StereoTriangulation, BrokenImagesAreInvalidWithAReasonNeverAThrow) {
  const SensorRig rig = test_rig();
  StereoTriangulation est("stereo", test_options(), rig);
  const Observation good = pair(rig, Box{});
  auto with = [&](cv::Mat l, cv::Mat r) {
    Observation o;
    o.stereo = StereoImages{std::move(l), std::move(r)};
    return o;
  };
  cv::Mat grey, f32, small;
  cv::cvtColor(good.stereo->left, grey, cv::COLOR_BGR2GRAY);
  good.stereo->left.convertTo(f32, CV_32FC3);
  cv::resize(good.stereo->right, small, cv::Size(160, 120));
  const std::vector<std::pair<Observation, std::string>> cases = {
      {with(cv::Mat(), good.stereo->right), "empty"},
      {with(good.stereo->left, cv::Mat()), "empty"},
      {with(grey, grey), "CV_8UC3"},
      {with(f32, f32), "CV_8UC3"},
      {with(good.stereo->left, small), "differ in size"},
      {with(cv::Mat(200, 320, CV_8UC3, cv::Scalar::all(90)), cv::Mat(200, 320, CV_8UC3, cv::Scalar::all(90))),
       "aspect ratio"},
      {Observation{}, "missing modality"},
  };
  for (const auto& [obs, expected] : cases) {
    Estimate e;
    EXPECT_NO_THROW(e = est.estimate(obs));
    EXPECT_FALSE(e.valid);
    EXPECT_NE(e.invalid_reason.find(expected), std::string::npos) << e.invalid_reason;
  }
  // A black pair (a dead camera) is well-formed but shows nothing.
  const Estimate black = est.estimate(
      with(cv::Mat::zeros(240, 320, CV_8UC3), cv::Mat::zeros(240, 320, CV_8UC3)));
  EXPECT_FALSE(black.valid);
  EXPECT_FALSE(black.invalid_reason.empty());
}

TEST(StereoTriangulation, OptionsValidationListsEveryProblemAtOnce) {
  StereoTriangulationOptions o;
  o.matching.block_size_px = 4;
  o.matching.max_depth_m = 0.1;
  o.foreground.ray_stride_px = 0;
  o.foreground.environment.resolution_m = -1;
  o.cluster.min_cluster_points = 1;
  o.cluster.max_width_m = 0.0;
  o.error_model.coverage = 1.5;
  const auto problems = o.validate();
  std::vector<std::string> keys;
  for (const auto& p : problems) keys.push_back(p.key);
  const std::vector<std::string> expected = {"matching.max_depth_m",
                                             "matching.block_size_px",
                                             "foreground.environment.resolution_m",
                                             "foreground.ray_stride_px",
                                             "cluster.min_cluster_points",
                                             "cluster.max_width_m",
                                             "error_model.coverage"};
  EXPECT_EQ(keys, expected);
  EXPECT_TRUE(StereoTriangulationOptions{}.validate().empty());
}

TEST(StereoTriangulation, RegistryBuildsItAndRejectsUnknownKeys) {
  EstimatorRegistry registry;
  register_stereo_triangulation(registry);
  const SensorRig rig = test_rig();
  const auto node = config::load_string("{type: stereo_triangulation, name: cam, cluster: {voxel_leaf_m: 0.02}}", "t");
  const auto est = registry.create(node, rig, "t");
  EXPECT_EQ(est->name(), "cam");
  EXPECT_NE(est->clone(), nullptr);
  const auto bad = config::load_string("{type: stereo_triangulation, cluster: {voxel_leaf: 0.02}}", "t");
  EXPECT_THROW(registry.create(bad, rig, "t"), ConfigError);
}

TEST(StereoTriangulation, CloneGivesTheSameEstimate) {
  const SensorRig rig = test_rig();
  StereoTriangulation est("stereo", test_options(), rig);
  const Observation obs = pair(rig, Box{});
  const auto copy = est.clone();
  const Estimate a = est.estimate(obs), b = copy->estimate(obs);
  ASSERT_TRUE(a.valid && b.valid);
  EXPECT_EQ(a.position_world_m, b.position_world_m);
}

// A calibration given in the options (as trifuse fit saves one) is the one estimate() uses, and
// fitted_config() writes it back, every value exact, with calibration off.
TEST(StereoTriangulation, ACalibrationInTheOptionsIsUsedAndFittedConfigWritesItBack) {
  const SensorRig rig = test_rig();
  StereoTriangulationOptions o = test_options();
  StereoCalibration c = StereoCalibration::defaults(o.error_model);
  c.scale = 4.0;
  c.offset_a_m[1] = Eigen::Vector2d(0.0125, -0.0375);
  c.feature_cov[2](0, 1) = c.feature_cov[2](1, 0) = 0.01;
  c.post_angle_sd_rad = {0.1, 0.2, 0.3};
  c.fitted = true;
  o.calibration = c;
  StereoTriangulation given("stereo", o, rig);
  StereoTriangulation plain("stereo", test_options(), rig);
  const Observation obs = pair(rig, Box{});
  const Estimate a = given.estimate(obs), b = plain.estimate(obs);
  ASSERT_TRUE(a.valid && b.valid);
  // Four times the covariance (to the offset's small shift of the depth it is taken at).
  EXPECT_NEAR(a.covariance_m2(0, 0), 4.0 * b.covariance_m2(0, 0), 0.01 * 4.0 * b.covariance_m2(0, 0));

  YAML::Node saved = given.fitted_config("");
  EXPECT_EQ(saved["type"].as<std::string>(), "stereo_triangulation");
  saved.remove("type");
  saved.remove("name");
  const auto back = config::load<StereoTriangulationOptions>(saved, "saved");
  EXPECT_FALSE(back.error_model.calibrate);
  ASSERT_TRUE(back.calibration.has_value());
  EXPECT_EQ(back.calibration->offset_a_m[1], c.offset_a_m[1]);
  EXPECT_EQ(back.calibration->feature_cov[2], c.feature_cov[2]);
  EXPECT_EQ(back.calibration->post_angle_sd_rad, c.post_angle_sd_rad);
  EXPECT_EQ(back.calibration->scale, 4.0);
  EXPECT_TRUE(back.calibration->fitted);

  saved["calibration"]["feature_cov"][0][1][0] = 5.0;  // no longer symmetric
  saved["calibration"]["scale"] = -1.0;
  try {
    config::load<StereoTriangulationOptions>(saved, "saved");
    FAIL();
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("calibration.feature_cov[0]"), std::string::npos) << w;
    EXPECT_NE(w.find("calibration.scale"), std::string::npos) << w;
  }
}

// The calibration learns a known offset per action and an error model that covers the residuals.
TEST(StereoCalibration, LearnsOffsetsAndAnHonestScale) {
  std::vector<CalibrationSample> samples;
  const std::array<Eigen::Vector2d, 3> offset = {Eigen::Vector2d(0.05, -0.02), Eigen::Vector2d(0.0, -0.04),
                                                 Eigen::Vector2d(-0.05, -0.02)};
  for (int i = 0; i < 300; ++i) {
    CalibrationSample s;
    const int k = i % 3;
    s.truth.direction = static_cast<Direction>(k);
    s.cluster.depth_m = 0.4 + 1.2 * ((i * 37) % 100) / 100.0;
    s.cluster.focal_px = 213.28;
    s.cluster.baseline_m = 0.06;
    s.cluster.lateral_min_m = -0.05;
    s.cluster.lateral_max_m = 0.05 + 0.05 * k;
    s.cluster.cov_lat_depth_m2 << 0.002, 0.0005 * (k - 1), 0.0005 * (k - 1), 0.001;
    s.cluster.centroid_world_m = Eigen::Vector3d(1.0, 0.5 + s.cluster.depth_m, 0.25);
    // Deterministic zero-mean noise of 1 cm.
    const Eigen::Vector2d noise(0.01 * std::sin(1.7 * i), 0.01 * std::cos(2.3 * i));
    s.truth.x_m = 1.0 + offset[k].x() + noise.x();
    s.truth.y_m = 0.5 + s.cluster.depth_m + offset[k].y() + noise.y();
    samples.push_back(s);
  }
  const StereoCalibration c = calibrate_stereo(samples, StereoErrorModelOptions{});
  ASSERT_TRUE(c.fitted);
  int covered = 0;
  for (const auto& s : samples) {
    const int k = static_cast<int>(s.truth.direction);
    EXPECT_NEAR((c.offset_a_m[k] + c.offset_b[k] * s.cluster.depth_m).x(), offset[k].x(), 0.01);
    const Estimate e = estimate_from_cluster(s.cluster, c);
    EXPECT_EQ(e.direction(), s.truth.direction);
    const Eigen::Vector2d r = e.position_world_m - Eigen::Vector2d(s.truth.x_m, s.truth.y_m);
    covered += r.dot(e.covariance_m2.inverse() * r) <= 5.991;
  }
  EXPECT_NEAR(covered / 300.0, 0.95, 0.03);
}

}  // namespace
}  // namespace trifuse::geometry
