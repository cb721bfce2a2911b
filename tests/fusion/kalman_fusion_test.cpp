// KalmanFusion and its ConstantVelocityFilter: tracking at constant velocity and the timeouts.
#include <gtest/gtest.h>

#include "scripted_estimator.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/fusion/constant_velocity_filter.hpp"
#include "trifuse/fusion/kalman_fusion.hpp"

namespace trifuse::fusion {
namespace {

using testing::script;
using testing::valid_at;

// A deterministic normal deviate (Box-Muller over a small LCG) for the test's noise.
struct Noise {
  std::uint64_t s = 12345;
  double uniform() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return ((s >> 11) + 0.5) * 0x1.0p-53;
  }
  double normal() { return std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * M_PI * uniform()); }
};

std::unique_ptr<Estimator> make_kalman(const std::string& extra = "") {
  static EstimatorRegistry reg = testing::make_registry();
  return reg.create(config::load_string("type: kalman\nmember: {type: scripted, name: m, needs: acoustic}\n"
                                        "timeouts: {camera_s: 0.5, acoustic_s: 1.0, pressure_s: 3.0}\n" + extra, "k.yaml"),
                    SensorRig::paper_default(), "k.yaml");
}

Observation obs_at(double t, bool acoustic = true, bool pressure = false) {
  Observation o;
  o.t_s = t;
  if (acoustic) o.ranges = RangeReadings{};
  if (pressure) o.pressure = PressureWindow{};
  return o;
}

TEST(ConstantVelocityFilter, ConvergesToTheTrueVelocity) {
  ConstantVelocityFilter f({0.01, 0.5, 100.0});
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * 1e-4;
  f.initialize(0.0, {0.0, 0.0}, R);
  for (int k = 1; k <= 200; ++k) {
    const double t = 0.25 * k;
    f.predict(t);
    ASSERT_TRUE(f.update(Eigen::Vector2d(0.1 * t, -0.05 * t), R));
  }
  EXPECT_NEAR(f.velocity_mps().x(), 0.1, 2e-3);
  EXPECT_NEAR(f.velocity_mps().y(), -0.05, 2e-3);
  EXPECT_LT(f.position_covariance_m2()(0, 0), 1e-4);
  // A far-off measurement is gated out and leaves the state alone.
  const Eigen::Vector2d before = f.position_m();
  double d2 = 0;
  EXPECT_FALSE(f.update(before + Eigen::Vector2d(1.0, 0.0), R, &d2));
  EXPECT_GT(d2, 100.0);
  EXPECT_EQ(f.position_m(), before);
}

// Tracks a target at constant velocity whose measurements have SD `true_sd` but claim `claimed_sd`;
// returns the fraction of post-convergence steps whose 95 % ellipse holds the truth. As in
// KalmanFusion, 4 gated measurements in a row restart the track.
double coverage_of_filter(ConstantVelocityFilter& f, double true_sd, double claimed_sd, int steps = 400) {
  Noise n;
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * claimed_sd * claimed_sd;
  int covered = 0, counted = 0, rejections = 0;
  for (int k = 0; k < steps; ++k) {
    const double t = 0.25 * k;
    const Eigen::Vector2d truth(0.5 + 0.02 * t, 1.0 - 0.01 * t);
    const Eigen::Vector2d z = truth + true_sd * Eigen::Vector2d(n.normal(), n.normal());
    if (!f.initialized()) {
      f.initialize(t, z, R);
      continue;
    }
    f.predict(t);
    if (!f.update(z, R)) {
      if (++rejections == 4) f.initialize(t, z, R), rejections = 0;
      continue;
    }
    rejections = 0;
    if (k < 100) continue;
    const Eigen::Vector2d r = f.position_m() - truth;
    ++counted;
    covered += r.dot(f.position_covariance_m2().inverse() * r) <= 5.991 ? 1 : 0;
  }
  return counted ? static_cast<double>(covered) / counted : 0.0;
}

TEST(ConstantVelocityFilter, LearnsTheNoiseScaleOfAnOverconfidentMember) {
  // The member claims 1 cm and is off by 5 cm: 25 times its variance.
  ConstantVelocityFilter fixed({0.01, 0.2, 13.82});
  const double fixed_coverage = coverage_of_filter(fixed, 0.05, 0.01);
  ConstantVelocityFilter adaptive({0.01, 0.2, 13.82, 20, 1.0, 100.0});
  const double adaptive_coverage = coverage_of_filter(adaptive, 0.05, 0.01);
  EXPECT_LT(fixed_coverage, 0.5);
  EXPECT_GE(adaptive_coverage, 0.85) << "without the scale: " << fixed_coverage;
  EXPECT_LE(adaptive_coverage, 0.99);
  EXPECT_GT(adaptive.noise_scale(), 25.0 * 0.6);
  EXPECT_LT(adaptive.noise_scale(), 25.0 * 1.6);
  // A new sequence starts from scale 1 again.
  adaptive.reset();
  EXPECT_EQ(adaptive.noise_scale(), 1.0);
}

TEST(ConstantVelocityFilter, AnHonestMemberKeepsAScaleNearOne) {
  ConstantVelocityFilter f({0.01, 0.2, 13.82, 20, 1.0, 100.0});
  const double coverage = coverage_of_filter(f, 0.03, 0.03);
  EXPECT_GE(f.noise_scale(), 1.0);
  EXPECT_LT(f.noise_scale(), 1.8);
  EXPECT_GE(coverage, 0.9) << "scale " << f.noise_scale();
}

TEST(ConstantVelocityFilter, TheScaleStaysWithinItsBounds) {
  ConstantVelocityFilter f({0.01, 0.2, 13.82, 20, 1.0, 4.0});
  coverage_of_filter(f, 0.05, 0.01);
  EXPECT_DOUBLE_EQ(f.noise_scale(), 4.0);
}

TEST(KalmanFusion, TracksAConstantVelocityTargetBetterThanItsMember) {
  Noise n;
  auto& s = script()["m"];
  s.clear();
  const double sd = 0.05;
  std::vector<double> ts;
  for (int k = 0; k < 120; ++k) {
    const double t = 0.25 * k;
    ts.push_back(t);
    s[testing::key(t)] = valid_at(0.6 + 0.02 * t + sd * n.normal(), 1.0 + 0.03 * t + sd * n.normal(), sd);
  }
  auto kf = make_kalman("accel_sd_mps2: 0.01\n");  // the target truly keeps its velocity
  kf->reset();
  double e_member = 0, e_filter = 0;
  int covered = 0, counted = 0;
  for (double t : ts) {
    const Estimate e = kf->estimate(obs_at(t));
    ASSERT_TRUE(e.valid) << e.invalid_reason;
    const Eigen::Vector2d truth(0.6 + 0.02 * t, 1.0 + 0.03 * t);
    if (t < 5.0) continue;  // after convergence
    ++counted;
    e_member += (s[testing::key(t)].position_world_m - truth).squaredNorm();
    const Eigen::Vector2d r = e.position_world_m - truth;
    e_filter += r.squaredNorm();
    covered += r.dot(e.covariance_m2.inverse() * r) <= 5.991 ? 1 : 0;
  }
  const double rmse_member = std::sqrt(e_member / counted), rmse_filter = std::sqrt(e_filter / counted);
  EXPECT_LT(rmse_filter, 0.5 * rmse_member) << rmse_filter << " vs " << rmse_member;
  EXPECT_GT(static_cast<double>(covered) / counted, 0.85);
}

TEST(KalmanFusion, PredictsWhileDataIsMissingAndTimesOut) {
  auto& s = script()["m"];
  s.clear();
  for (int k = 0; k <= 8; ++k) s[testing::key(0.25 * k)] = valid_at(1.0 + 0.01 * k, 2.0, 0.02);  // until t = 2.0
  auto kf = make_kalman();
  kf->reset();
  double last_var = 0;
  for (int k = 0; k <= 8; ++k) ASSERT_TRUE(kf->estimate(obs_at(0.25 * k)).valid);
  // The member is silent from t = 2.25: the acoustic timeout is 1 s, so t <= 3.0 predicts.
  for (double t : {2.25, 2.5, 2.75, 3.0}) {
    const Estimate e = kf->estimate(obs_at(t));
    ASSERT_TRUE(e.valid) << t << ": " << e.invalid_reason;
    EXPECT_GT(e.covariance_m2(0, 0), last_var) << "prediction must grow the covariance";
    last_var = e.covariance_m2(0, 0);
  }
  const Estimate late = kf->estimate(obs_at(3.25));
  EXPECT_FALSE(late.valid);
  EXPECT_NE(late.invalid_reason.find("timeout"), std::string::npos) << late.invalid_reason;
  // A sequence start forgets the track.
  kf->reset();
  EXPECT_FALSE(kf->estimate(obs_at(10.0)).valid);
}

TEST(KalmanFusion, TheTimeoutIsThatOfTheModalitiesThatFedTheLastUpdate) {
  auto& s = script()["m"];
  s.clear();
  s[testing::key(0.0)] = valid_at(1.0, 2.0, 0.02);
  auto kf = make_kalman();
  kf->reset();
  // The observation carried pressure too, but the member reads acoustic only: 1 s, not 3 s.
  ASSERT_TRUE(kf->estimate(obs_at(0.0, true, true)).valid);
  EXPECT_TRUE(kf->estimate(obs_at(1.0)).valid);
  EXPECT_FALSE(kf->estimate(obs_at(1.5)).valid);
}

TEST(KalmanFusion, TimeGoingBackwardsRestartsTheFilter) {
  auto& s = script()["m"];
  s.clear();
  s[testing::key(1.0)] = valid_at(1.0, 2.0, 0.02);
  s[testing::key(0.5)] = valid_at(1.0, 2.0, 0.02);
  auto kf = make_kalman();
  ASSERT_TRUE(kf->estimate(obs_at(1.0)).valid);
  const Estimate e = kf->estimate(obs_at(0.5));
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.invalid_reason.find("backwards"), std::string::npos);
}

TEST(KalmanFusion, OptionsListEveryProblem) {
  KalmanFusionOptions o;
  o.accel_sd_mps2 = -1;
  o.direction_stay = 2;
  o.timeouts.camera_s = -1;
  o.adaptive_noise.window = -1;
  o.adaptive_noise.max_scale = 0.5;  // below min_scale
  const auto p = o.validate();
  ASSERT_EQ(p.size(), 6u);  // member missing, accel, stay, timeout, window, max_scale
  EXPECT_EQ(p[0].key, "member");
  EXPECT_EQ(p[4].key, "adaptive_noise.window");
  EXPECT_EQ(p[5].key, "adaptive_noise.max_scale");
}

}  // namespace
}  // namespace trifuse::fusion
