// Visibility: beams that see the target, the share in view, the wake ratio and the CRLB.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "trifuse/eval/visibility.hpp"
#include "trifuse/sim/ranger_model.hpp"
#include "trifuse/sim/scene.hpp"

namespace trifuse::eval {
namespace {

GroundTruth truth(double x, double y, double heading_deg = 0.0) {
  GroundTruth t;
  t.x_m = x;
  t.y_m = y;
  t.heading_rad = heading_deg * M_PI / 180.0;
  return t;
}

TEST(Visibility, StraightAheadEveryBeamSeesTheTarget) {
  const SensorRig rig = SensorRig::paper_default();
  EXPECT_EQ(beams_seeing(rig, {}, truth(1.0, 1.9)).size(), 4u);
  EXPECT_EQ(beams_seeing(rig, {}, truth(1.0, 0.9)).size(), 4u);
}

TEST(Visibility, FarToTheSideAtCloseRangeNoBeamSeesIt) {
  const SensorRig rig = SensorRig::paper_default();
  // (0.4, 0.7): 0.6 m to the side at 0.2 m ahead, about 70 deg off every beam axis.
  EXPECT_TRUE(beams_seeing(rig, {}, truth(0.4, 0.7)).empty());
  EXPECT_DOUBLE_EQ(in_view_fraction(rig, {}, truth(0.4, 0.7)), 0.0);
}

TEST(Visibility, InViewFollowsTheFieldOfView) {
  const SensorRig rig = SensorRig::paper_default();
  EXPECT_DOUBLE_EQ(in_view_fraction(rig, {}, truth(1.0, 1.9)), 1.0);
  const double side = in_view_fraction(rig, {}, truth(0.6, 0.9));
  EXPECT_GT(side, 0.0);
  EXPECT_LT(side, 1.0);
}

TEST(Visibility, EnvelopeSamplesFollowTheHeading) {
  TargetEnvelope env;
  const auto pts = env.points_world(truth(1.0, 2.0, 90.0));  // heading toward -x
  ASSERT_EQ(pts.size(), 105u);
  double min_x = 1e9;
  for (const auto& p : pts) min_x = std::min(min_x, p.x());
  EXPECT_NEAR(min_x, 1.0 - 0.31, 1e-9);
}

TEST(Visibility, WakeRatioIsTheStrongestPortOverItsStillWaterSd) {
  PressureWindow w;
  w.p_rel_pa = Eigen::MatrixXd::Zero(2, 4);
  w.p_rel_pa.row(1) << 3, -3, 3, -3;  // RMS 3
  CaseNoise n;
  n.still_sd_pa = Eigen::Vector2d(1.0, 1.5);
  EXPECT_DOUBLE_EQ(wake_rms_ratio(w, n), 2.0);
  n.still_sd_pa = Eigen::Vector3d(1, 1, 1);
  EXPECT_TRUE(std::isnan(wake_rms_ratio(w, n)));  // port count mismatch
}

TEST(Visibility, CrlbMatchesTheFisherInformationByHand) {
  SensorRig rig = SensorRig::paper_default();
  const GroundTruth t = truth(1.0, 1.5);
  RangeReadings r;
  r.range_m = Eigen::Vector4d(1.0, 1.0, 1.0, std::nan(""));
  CaseNoise n;
  n.range_sigma_m = Eigen::Vector4d(0.005, 0.005, 0.01, 0.005);
  const auto b = range_crlb_m(rig, t, {0, 1, 2, 3}, r, n);
  ASSERT_TRUE(b.has_value());
  Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d s = T * rig.rangers[static_cast<std::size_t>(i)].position_head_m;
    const Eigen::Vector2d u = (Eigen::Vector2d(t.x_m, t.y_m) - s.head<2>()).normalized();
    J += u * u.transpose() / (n.range_sigma_m[i] * n.range_sigma_m[i]);
  }
  EXPECT_NEAR(*b, std::sqrt(J.inverse().trace()), 1e-12);
  // Laterally ill-conditioned: the bound is far above the range noise.
  EXPECT_GT(*b, 0.05);
  // One beam with an echo: no bound.
  EXPECT_FALSE(range_crlb_m(rig, t, {3, 0}, RangeReadings{Eigen::Vector4d(std::nan(""), 1.0, 1.0, 1.0), {}}, n).has_value());
}

// What crlb_m assumes and the simulated leader does not: a point target, whose range moves with
// the unit vector u from each ranger. The leader's tail is a flat disc: straight ahead, every
// beam's (noiseless) first echo comes off that face and does not move when the leader moves
// sideways, so the x information the bound credits is not in the echoes. An estimator's
// rmse_over_crlb above 1 on these rows is the bound's optimism, not only the estimator's loss.
TEST(Visibility, ThePointTargetCrlbCreditsLateralInformationTheFlatTailDoesNotGive) {
  const SensorRig rig = SensorRig::paper_default();
  const sim::RangerModel ranger(sim::AcousticSimOptions{}, sim::Water::pool(), rig.rangers);
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  const auto echo_range = [&](double x, double y, int beam, bool* target) {
    sim::TargetPose pose;
    pose.x_m = x;
    pose.y_m = y;
    pose.z_m = T.translation().z();
    const sim::PingTruth e = ranger.echo(sim::Scene(sim::PoolGeometry{}, sim::TargetGeometry{}, pose), T, beam);
    *target = e.echo == sim::EchoSource::kTarget;
    return e.true_range_m;
  };
  const double h = 0.005;
  for (double y : {0.9, 1.7}) {
    double point_ux = 0.0;
    int heard = 0;
    for (int i = 0; i < static_cast<int>(rig.rangers.size()); ++i) {
      bool t0 = false, tx1 = false, tx2 = false, ty1 = false, ty2 = false;
      echo_range(1.0, y, i, &t0);
      const double gx = (echo_range(1.0 + h, y, i, &tx1) - echo_range(1.0 - h, y, i, &tx2)) / (2 * h);
      const double gy = (echo_range(1.0, y + h, i, &ty1) - echo_range(1.0, y - h, i, &ty2)) / (2 * h);
      if (!(t0 && tx1 && tx2 && ty1 && ty2)) continue;
      ++heard;
      const Eigen::Vector3d s = T * rig.rangers[static_cast<std::size_t>(i)].position_head_m;
      const Eigen::Vector2d u = (Eigen::Vector2d(1.0, y) - s.head<2>()).normalized();
      point_ux = std::max(point_ux, std::abs(u.x()));
      EXPECT_NEAR(gy, 1.0, 0.05) << "y " << y << " beam " << i;  // the echo follows the leader in range
      EXPECT_LT(std::abs(gx), 0.03) << "y " << y << " beam " << i;  // ... and not sideways
    }
    EXPECT_EQ(heard, 4) << "y " << y;
    EXPECT_GT(point_ux, 0.07) << "y " << y;  // what the point model credits the outer beams with
  }
}

}  // namespace
}  // namespace trifuse::eval
