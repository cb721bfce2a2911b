// OAFM on cases a pinhole camera lets one compute by hand.
#include "trifuse/learned/oafm.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace trifuse::learned {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// The paper's rig with one ranger straight ahead, 14 cm below the left camera's centre and 3 cm
/// to its right: its beam axis is parallel to the optical axis.
SensorRig straight_rig() {
  SensorRig rig = SensorRig::paper_default();
  Ranger r;
  r.name = "a0";
  r.position_head_m = {0.0, 0.0, -0.07};
  r.yaw_deg = 0.0;
  r.pitch_deg = 0.0;
  r.half_angle_deg = 18.0;
  rig.rangers = {r};
  rig.camera.intrinsics.distortion.setZero();
  return rig;
}

TEST(Oafm, BeamStraightAheadCentresTheGaussianWhereThePinholeSays) {
  const SensorRig rig = straight_rig();
  const int n = 224;
  const Oafm oafm(rig, n, n, OafmOptions{});
  const PinholeIntrinsics k = rig.camera.intrinsics.scaled_to(n, n);
  const Eigen::Vector3d cam = rig.camera.T_head_left.translation_m;
  const double range = 1.5;
  // Beam centre in the optical frame: x right, y down, z forward.
  const double x = 0.0 - cam.x(), y = -(-0.07 - cam.z()), z = range;
  const double mu_u = k.fx_px * x / z + k.cx_px;
  const double mu_v = k.fy_px * y / z + k.cy_px;
  // The cross-section is a disc facing the camera: its image is a circle of radius f tan(18 deg).
  const double sigma_u = 2.0 * k.fx_px * std::tan(18.0 * kDeg) / 4.0;
  const double sigma_v = 2.0 * k.fy_px * std::tan(18.0 * kDeg) / 4.0;

  const auto g = oafm.joint(Eigen::VectorXd::Constant(1, range));
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->mu_u, mu_u, 1e-9);
  EXPECT_NEAR(g->mu_v, mu_v, 1e-9);
  EXPECT_NEAR(g->sigma_u, sigma_u, 1e-9);
  EXPECT_NEAR(g->sigma_v, sigma_v, 1e-9);

  const cv::Mat h = oafm.heatmap(Eigen::VectorXd::Constant(1, range));
  ASSERT_EQ(h.type(), CV_32FC1);
  ASSERT_EQ(h.rows, n);
  ASSERT_EQ(h.cols, n);
  cv::Point peak;
  double peak_value = 0;
  cv::minMaxLoc(h, nullptr, &peak_value, nullptr, &peak);
  EXPECT_EQ(peak.x, static_cast<int>(std::lround(mu_u)));
  EXPECT_EQ(peak.y, static_cast<int>(std::lround(mu_v)));
  // One sigma from the mean along u the value is exp(-1/2) of the (unit) peak.
  const int v0 = static_cast<int>(std::lround(mu_v));
  const int u1 = static_cast<int>(std::lround(mu_u + sigma_u));
  const double dv = (v0 - mu_v) / sigma_v, du = (u1 - mu_u) / sigma_u;
  EXPECT_NEAR(h.at<float>(v0, u1), std::exp(-0.5 * (du * du + dv * dv)), 1e-5);
}

TEST(Oafm, RangeMovesTheCentreTowardTheBeamAxisAndKeepsTheAngularSize) {
  const SensorRig rig = straight_rig();
  const Oafm oafm(rig, 112, 112, OafmOptions{});
  const auto near = oafm.joint(Eigen::VectorXd::Constant(1, 0.5));
  const auto far = oafm.joint(Eigen::VectorXd::Constant(1, 2.5));
  ASSERT_TRUE(near && far);
  const double cy = oafm.intrinsics().cy_px;
  EXPECT_GT(near->mu_v - cy, 4.0 * (far->mu_v - cy) * 0.99);  // offset falls as 1 / range
  EXPECT_NEAR(near->sigma_u, far->sigma_u, 1e-9);
}

TEST(Oafm, NoBeamSeeingTheTargetGivesAnAllZeroChannel) {
  const Oafm oafm(SensorRig::paper_default(), 112, 112, OafmOptions{});
  for (const Eigen::VectorXd& r : {Eigen::VectorXd(Eigen::VectorXd::Constant(4, kNaN)),
                                   Eigen::VectorXd(Eigen::VectorXd::Constant(4, 3.5)),   // the end wall
                                   Eigen::VectorXd(Eigen::VectorXd::Constant(4, 0.05)),  // blind zone
                                   Eigen::VectorXd()}) {
    EXPECT_FALSE(oafm.joint(r).has_value());
    EXPECT_EQ(cv::countNonZero(oafm.heatmap(r)), 0);
  }
}

TEST(Oafm, JointOfJBeamsAveragesMeansAndAddsVariances) {
  const SensorRig rig = SensorRig::paper_default();
  const Oafm oafm(rig, 112, 112, OafmOptions{});
  const double r = 1.2;
  std::vector<ImageGaussian> singles;
  for (int j = 0; j < 4; ++j) {
    Eigen::VectorXd one = Eigen::VectorXd::Constant(4, kNaN);
    one[j] = r;
    const auto g = oafm.joint(one);  // J = 1: the single cone's Gaussian
    ASSERT_TRUE(g.has_value());
    singles.push_back(*g);
  }
  // Fanned beams land left to right in the image.
  for (int j = 1; j < 4; ++j) EXPECT_GT(singles[j].mu_u, singles[j - 1].mu_u);
  for (int count : {2, 4}) {
    Eigen::VectorXd ranges = Eigen::VectorXd::Constant(4, kNaN);
    double mu_u = 0, mu_v = 0, var_u = 0, var_v = 0;
    for (int j = 4 - count; j < 4; ++j) {
      ranges[j] = r;
      mu_u += singles[j].mu_u / count;
      mu_v += singles[j].mu_v / count;
      var_u += singles[j].sigma_u * singles[j].sigma_u;
      var_v += singles[j].sigma_v * singles[j].sigma_v;
    }
    const auto g = oafm.joint(ranges);
    ASSERT_TRUE(g.has_value()) << "J = " << count;
    EXPECT_NEAR(g->mu_u, mu_u, 1e-9);
    EXPECT_NEAR(g->mu_v, mu_v, 1e-9);
    EXPECT_NEAR(g->sigma_u, std::sqrt(var_u), 1e-9);
    EXPECT_NEAR(g->sigma_v, std::sqrt(var_v), 1e-9);
  }
}

TEST(Oafm, HeatmapValuesLieInZeroOne) {
  const Oafm oafm(SensorRig::paper_default(), 96, 96, OafmOptions{});
  cv::RNG rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd r(4);
    for (int j = 0; j < 4; ++j) r[j] = rng.uniform(0.0, 1.0) < 0.2 ? kNaN : rng.uniform(0.05, 3.6);
    const cv::Mat h = oafm.heatmap(r);
    double lo = 0, hi = 0;
    cv::minMaxLoc(h, &lo, &hi);
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 1.0);
  }
}

TEST(Oafm, RgbaStacksTheResizedRgbImageAndTheHeatmap) {
  const Oafm oafm(SensorRig::paper_default(), 64, 64, OafmOptions{});
  cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar(255, 0, 51));  // blue 255, green 0, red 51
  Eigen::VectorXd r = Eigen::VectorXd::Constant(4, kNaN);
  r[1] = 1.0;
  const cv::Mat rgba = oafm.rgba(bgr, r);
  ASSERT_EQ(rgba.type(), CV_32FC4);
  ASSERT_EQ(rgba.size(), cv::Size(64, 64));
  const cv::Vec4f px = rgba.at<cv::Vec4f>(10, 10);
  EXPECT_NEAR(px[0], 0.2f, 1e-6);  // red
  EXPECT_NEAR(px[1], 0.0f, 1e-6);
  EXPECT_NEAR(px[2], 1.0f, 1e-6);  // blue
  std::vector<cv::Mat> ch;
  cv::split(rgba, ch);
  EXPECT_EQ(cv::norm(ch[3], oafm.heatmap(r), cv::NORM_INF), 0.0);
  EXPECT_THROW(oafm.rgba(cv::Mat(), r), ModelError);
}

TEST(Oafm, CrossSectionBehindTheCameraIsNotProjected) {
  Ranger back;
  back.yaw_deg = 180.0;
  const auto b = project_cross_section(back, 1.0, SensorRig::paper_default().camera.intrinsics,
                                       SensorRig::paper_default().camera.T_head_left_optical(), 90);
  EXPECT_FALSE(b.has_value());
}

TEST(Oafm, OptionsValidateEveryProblemAtOnce) {
  OafmOptions o;
  o.gamma_u = 0;
  o.gamma_v = -1;
  o.upper_m = 0.05;
  o.rim_samples = 2;
  o.min_valid_fraction = 1.5;
  EXPECT_EQ(o.validate().size(), 5u);
  EXPECT_THROW(Oafm(SensorRig::paper_default(), 64, 64, o), ConfigError);
}

}  // namespace
}  // namespace trifuse::learned
