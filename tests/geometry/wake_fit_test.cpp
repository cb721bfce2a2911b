// wake_fit: cost functors against numerical derivatives; the estimator on synthetic windows
// made here from a simple jet model of the test's own; broken inputs; options validation.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include "geometry/wake_features.hpp"
#include "geometry/wake_jet_model.hpp"
#include "geometry/wake_solver.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/core/estimator_registry.hpp"
#include "trifuse/geometry/geometry_estimators.hpp"
#include "trifuse/geometry/wake_fit.hpp"

namespace trifuse::geometry {
namespace {

// A deterministic Gaussian stream (LCG + Box-Muller), so the test needs no library RNG.
class Gauss {
 public:
  explicit Gauss(unsigned long long seed) : s_(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(next() >> 11) + 0.5) / 9007199254740992.0;
    const double u2 = (static_cast<double>(next() >> 11) + 0.5) / 9007199254740992.0;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  unsigned long long next() { return s_ = s_ * 6364136223846793005ULL + 1442695040888963407ULL; }
  unsigned long long s_;
};

// The test's own jet: Gaussian velocity profile of radius hypot(0.02, 0.2 s), centreline 0.02 / radius
// m/s, read head-on; fluctuation a third of the mean. Ports as the paper's rig.
struct TestLeader {
  double x, y;
  bool left_jet, right_jet;
  double heading = 0.0;
};

Eigen::MatrixXd synthetic_window(const SensorRig& rig, const TestLeader* leader, unsigned long long seed) {
  const int n = 64;
  Gauss g(seed);
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  Eigen::MatrixXd w(static_cast<Eigen::Index>(rig.pressure_ports.size()), n);
  for (std::size_t k = 0; k < rig.pressure_ports.size(); ++k) {
    const Eigen::Vector3d q = T * rig.pressure_ports[k].position_head_m;
    double mean = 0.0;
    if (leader) {
      const Eigen::Vector2d fwd(-std::sin(leader->heading), std::cos(leader->heading));
      const Eigen::Vector2d right(std::cos(leader->heading), std::sin(leader->heading));
      for (int side : {-1, 1}) {
        if ((side < 0 && !leader->left_jet) || (side > 0 && !leader->right_jet)) continue;
        const Eigen::Vector2d o = Eigen::Vector2d(leader->x, leader->y) + side * 0.05 * right;
        const Eigen::Vector3d v(q.x() - o.x(), q.y() - o.y(), q.z() - T.translation().z());
        const double s = -(v.x() * fwd.x() + v.y() * fwd.y());
        if (s <= 0) continue;
        const double r2 = v.squaredNorm() - s * s;
        const double b = std::hypot(0.02, 0.2 * s), u = 0.02 / b * std::exp(-std::log(2.0) * r2 / (b * b));
        mean += 0.5 * 998.0 * u * u * std::pow(fwd.y(), 2);
      }
    }
    double drift = 0.0;
    for (int c = 0; c < n; ++c) {
      drift = 0.9 * drift + 0.6 * g();
      w(static_cast<Eigen::Index>(k), c) = mean * (1.0 + 0.33 * g()) + 2.8 * g() + drift;
    }
  }
  return w;
}

// Options matched to the test's jet (what fit() would find for it).
WakeFitOptions matched_options() {
  WakeFitOptions o;
  o.jet.spread_rate = 0.2;
  o.jet.core_radius_m = 0.02;
  o.jet.strength_m2_per_s = 0.02 * 0.02 / 0.02;  // u_c b = 0.02 m^2/s at the core
  o.jet.turbulence_intensity = 0.17;
  o.jet.turbulence_width_ratio = 1.0;
  o.jet.turbulence_growth_m = 20.0;
  o.jet.side_coefficient = 0.0;
  o.noise.still_fluct_pa = std::sqrt(2.8 * 2.8 + 0.6 * 0.6 / 1.9);
  o.noise.fluct_sd_pa = 0.3;
  o.noise.ports_fluct2_pa2 = o.noise.still_fluct_pa * o.noise.still_fluct_pa;
  o.noise.ports_fluct2_sd_pa2 = 0.6;
  o.noise.port_mean_sd_pa = 1.5;
  o.noise.ports_mean_sd_pa = 0.6;
  return o;
}

Observation observation(const Eigen::MatrixXd& p) {
  Observation obs;
  obs.pressure = PressureWindow{p, 0.5, 31.5};
  return obs;
}

// ---------------------------------------------------------------- derivatives

template <class Functor, int kResiduals, int kParams>
void expect_jacobian_matches_numeric(Functor* f, int residuals, std::vector<double> x) {
  std::unique_ptr<ceres::CostFunction> ad, nd;
  if constexpr (kResiduals == ceres::DYNAMIC) {
    ad.reset(new ceres::AutoDiffCostFunction<Functor, ceres::DYNAMIC, kParams>(new Functor(*f), residuals));
    nd.reset(new ceres::NumericDiffCostFunction<Functor, ceres::CENTRAL, ceres::DYNAMIC, kParams>(
        new Functor(*f), ceres::TAKE_OWNERSHIP, residuals));
  } else {
    ad.reset(new ceres::AutoDiffCostFunction<Functor, kResiduals, kParams>(new Functor(*f)));
    nd.reset(new ceres::NumericDiffCostFunction<Functor, ceres::CENTRAL, kResiduals, kParams>(new Functor(*f)));
  }
  delete f;
  const double* params[] = {x.data()};
  std::vector<double> ra(residuals), rn(residuals), ja(residuals * kParams), jn(residuals * kParams);
  double* jac_a[] = {ja.data()};
  double* jac_n[] = {jn.data()};
  ASSERT_TRUE(ad->Evaluate(params, ra.data(), jac_a));
  ASSERT_TRUE(nd->Evaluate(params, rn.data(), jac_n));
  double scale = 0.0;
  for (double v : ja) scale = std::max(scale, std::abs(v));
  ASSERT_GT(scale, 0.0);
  for (std::size_t i = 0; i < ja.size(); ++i) EXPECT_NEAR(ja[i], jn[i], 1e-5 * scale + 1e-7) << "entry " << i;
}

struct Fixture {
  SensorRig rig = SensorRig::paper_default();
  WakeFitOptions o = matched_options();
  wake::PortGeometry g = wake::port_geometry(rig, o);
  wake::FrameData f;
  std::array<double, wake::kConstCount> c = wake::pack(o.jet);
  Fixture() {
    const TestLeader leader{1.02, 0.75, true, true};
    wake::WindowFeatures wf;
    EXPECT_EQ(wake::window_features({synthetic_window(rig, &leader, 3), 0.5, 0.0}, 9, WakeFitOptions{}, wf), "");
    f = wake::frame_data(wf, o.noise, 0.2);
  }
};

TEST(WakeFitCost, PoseCostMatchesNumericDerivatives) {
  Fixture fx;
  for (int h = 0; h < 3; ++h) {
    const double heading = wake::hypothesis_heading_rad(h, fx.o) + 0.05;
    expect_jacobian_matches_numeric<wake::PoseCost, ceres::DYNAMIC, wake::kPoseCount>(
        new wake::PoseCost(&fx.g, wake::jets_for(h), &fx.f, fx.c.data()), 18,
        {1.0 + 0.1 * (1 - h), 0.78, heading, 0.1});
  }
}

TEST(WakeFitCost, ConstantsCostMatchesNumericDerivatives) {
  Fixture fx;
  std::vector<double> c(fx.c.begin(), fx.c.end());
  c[wake::kSideCoefficient] = -0.2;
  c[wake::kJetHeight] = 0.01;
  expect_jacobian_matches_numeric<wake::ConstantsCost, ceres::DYNAMIC, wake::kConstCount>(
      new wake::ConstantsCost(&fx.g, wake::jets_for(0), &fx.f, Eigen::Vector4d(0.8, 0.72, 0.7, 0.0)), 18, c);
  expect_jacobian_matches_numeric<wake::ConstantsCost, ceres::DYNAMIC, wake::kConstCount>(
      new wake::ConstantsCost(&fx.g, wake::jets_for(1), &fx.f, Eigen::Vector4d(1.01, 0.8, 0.02, 0.0)), 18, c);
}

TEST(WakeFitCost, PriorsMatchNumericDerivatives) {
  expect_jacobian_matches_numeric<wake::ScalarPrior, 1, wake::kPoseCount>(new wake::ScalarPrior(2, 0.3, 0.17), 1,
                                                                         {1.0, 0.8, 0.5, 0.1});
  Eigen::Matrix2d cov;
  cov << 0.04, 0.01, 0.01, 0.09;
  expect_jacobian_matches_numeric<wake::PositionPrior, 2, wake::kPoseCount>(
      new wake::PositionPrior({0.9, 1.0}, cov), 2, {1.0, 0.8, 0.5, 0.1});
}

// ---------------------------------------------------------------- the estimator

TEST(WakeFit, StrongStraightWakeIsValidStraightAndNear) {
  const SensorRig rig = SensorRig::paper_default();
  WakeFitEstimator est("wake_fit", matched_options(), rig);
  const TestLeader leader{1.0, 0.75, true, true};
  const Estimate e = est.estimate(observation(synthetic_window(rig, &leader, 11)));
  ASSERT_TRUE(e.valid) << e.invalid_reason;
  EXPECT_EQ(e.direction(), Direction::kStraight);
  EXPECT_EQ(classify_direction(e.d), Direction::kStraight);
  EXPECT_GT(e.direction_prob[1], 0.8);
  EXPECT_LT((e.position_world_m - Eigen::Vector2d(1.0, 0.75)).norm(), 0.08);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(e.covariance_m2);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  EXPECT_DOUBLE_EQ(e.covariance_m2(0, 1), e.covariance_m2(1, 0));
  ASSERT_TRUE(e.heading_rad.has_value());
  EXPECT_LT(std::abs(*e.heading_rad), 0.3);
}

TEST(WakeFit, AWindowNoWakeOfTheModelExplainsIsInvalidWithAReason) {
  // The same strong wake, fitted, against a bound it passes and one it cannot: past the bound
  // the window is a disturbance the model does not know (a current), not a leader.
  const SensorRig rig = SensorRig::paper_default();
  const TestLeader leader{1.0, 0.75, true, true};
  const Observation obs = observation(synthetic_window(rig, &leader, 1));
  WakeFitOptions o = matched_options();
  ASSERT_TRUE(WakeFitEstimator("wf", o, rig).estimate(obs).valid);  // no bound before fit()
  o.fit_gate_residual = 1e-3;
  const Estimate e = WakeFitEstimator("wf", o, rig).estimate(obs);
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.invalid_reason.find("does not fit a wake the model knows"), std::string::npos) << e.invalid_reason;
  o.fit_gate_factor = 0.0;  // the test off
  EXPECT_TRUE(WakeFitEstimator("wf", o, rig).estimate(obs).valid);
}

TEST(WakeFit, PureNoiseIsInvalid) {
  const SensorRig rig = SensorRig::paper_default();
  WakeFitEstimator est("wake_fit", matched_options(), rig);
  int invalid = 0;
  for (unsigned long long seed = 1; seed <= 20; ++seed) {
    const Estimate e = est.estimate(observation(synthetic_window(rig, nullptr, seed)));
    if (!e.valid) {
      ++invalid;
      EXPECT_NE(e.invalid_reason.find("no wake above the still-water noise"), std::string::npos) << e.invalid_reason;
    }
  }
  EXPECT_GE(invalid, 19);
}

TEST(WakeFit, OneSidedWakeGivesThatSidesAction) {
  // L: thruster #1 reversed, the leader turned +45 deg: only the right thruster's jet reaches
  // the head, from the left front, and loads the ports on the head's right. R mirrors it.
  const SensorRig rig = SensorRig::paper_default();
  WakeFitOptions o = matched_options();
  o.prior_left.mean_m = {0.8, 0.7};
  o.prior_right.mean_m = {1.2, 0.7};
  o.prior_straight.mean_m = {1.0, 0.9};
  for (auto* p : {&o.prior_left, &o.prior_right, &o.prior_straight}) p->sd_m = {0.15, 0.2};
  WakeFitEstimator est("wake_fit", o, rig);
  const TestLeader left{0.8, 0.7, false, true, 45.0 * M_PI / 180.0};
  const TestLeader right{1.2, 0.7, true, false, -45.0 * M_PI / 180.0};
  const Estimate el = est.estimate(observation(synthetic_window(rig, &left, 5)));
  const Estimate er = est.estimate(observation(synthetic_window(rig, &right, 6)));
  ASSERT_TRUE(el.valid) << el.invalid_reason;
  ASSERT_TRUE(er.valid) << er.invalid_reason;
  // A jet that crosses the face plane beside the ports loads them alike whether it comes from
  // the left front (L) or the right front (R), so the fit cannot promise which turn it is (see
  // the report); what it must do is call it a turn, not straight, and treat mirror images alike.
  EXPECT_GT(el.direction_prob[0] + el.direction_prob[2], 2.0 * el.direction_prob[1]);
  EXPECT_GT(er.direction_prob[0] + er.direction_prob[2], 2.0 * er.direction_prob[1]);
  EXPECT_NE(el.direction(), Direction::kStraight);
  EXPECT_NE(er.direction(), Direction::kStraight);
}

TEST(WakeFit, MirrorImagesGiveMirroredEstimates) {
  // The rig and the priors are symmetric about x = 1.0: the window of a leader at x under L,
  // with its columns swapped, is the window of a leader at 2 - x under R.
  const SensorRig rig = SensorRig::paper_default();
  WakeFitOptions o = matched_options();
  o.prior_left.mean_m = {0.8, 0.7};
  o.prior_right.mean_m = {1.2, 0.7};
  WakeFitEstimator est("wake_fit", o, rig);
  const TestLeader left{0.8, 0.7, false, true, 45.0 * M_PI / 180.0};
  const Eigen::MatrixXd w = synthetic_window(rig, &left, 21);
  Eigen::MatrixXd mirrored = w;
  for (int row = 0; row < 3; ++row) mirrored.row(3 * row) = w.row(3 * row + 2), mirrored.row(3 * row + 2) = w.row(3 * row);
  const Estimate a = est.estimate(observation(w)), b = est.estimate(observation(mirrored));
  ASSERT_TRUE(a.valid && b.valid);
  EXPECT_NEAR(a.direction_prob[0], b.direction_prob[2], 0.02);
  EXPECT_NEAR(a.direction_prob[1], b.direction_prob[1], 0.02);
  EXPECT_NEAR(a.position_world_m.x(), 2.0 - b.position_world_m.x(), 0.01);
  EXPECT_NEAR(a.position_world_m.y(), b.position_world_m.y(), 0.01);
}

TEST(WakeFit, BrokenWindowsAreInvalidWithAReason) {
  const SensorRig rig = SensorRig::paper_default();
  WakeFitEstimator est("wake_fit", matched_options(), rig);
  const TestLeader leader{1.0, 0.75, true, true};
  const Eigen::MatrixXd good = synthetic_window(rig, &leader, 1);
  Eigen::MatrixXd nan = good, inf = good;
  nan(3, 10) = std::numeric_limits<double>::quiet_NaN();
  inf(0, 0) = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<Eigen::MatrixXd, std::string>> cases = {
      {Eigen::MatrixXd(), "empty"},
      {nan, "NaN"},
      {inf, "infinite"},
      {good.topRows(8), "8 ports"},
      {good.leftCols(5), "5 samples"},
  };
  for (const auto& [window, words] : cases) {
    Estimate e;
    EXPECT_NO_THROW(e = est.estimate(observation(window)));
    EXPECT_FALSE(e.valid);
    EXPECT_NE(e.invalid_reason.find(words), std::string::npos) << e.invalid_reason;
  }
  Observation none;
  EXPECT_FALSE(est.estimate(none).valid);
  Observation bad_period = observation(good);
  bad_period.pressure->period_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(est.estimate(bad_period).valid);
}

// A stuck or saturated port (the faults variant's pressure_stuck, pressure_saturated) is a broken
// sensor, not a wake: the window is refused with the port named, so a fused pipeline falls back.
TEST(WakeFit, StuckOrSaturatedPortIsABrokenSensorNotAWake) {
  const SensorRig rig = SensorRig::paper_default();
  WakeFitEstimator est("wake_fit", matched_options(), rig);
  const TestLeader leader{1.0, 0.75, true, true};
  const Eigen::MatrixXd good = synthetic_window(rig, &leader, 1);
  ASSERT_TRUE(est.estimate(observation(good)).valid);
  Eigen::MatrixXd saturated = good, stuck = good;
  saturated.block(8, 50, 1, 14).setConstant(98000.0);  // full scale from sample 50
  stuck.block(4, 40, 1, 24).setConstant(stuck(4, 40));  // holds its value from sample 40
  const Estimate a = est.estimate(observation(saturated));
  EXPECT_FALSE(a.valid);
  EXPECT_NE(a.invalid_reason.find("port 8"), std::string::npos) << a.invalid_reason;
  EXPECT_NE(a.invalid_reason.find("saturated"), std::string::npos) << a.invalid_reason;
  const Estimate b = est.estimate(observation(stuck));
  EXPECT_FALSE(b.valid);
  EXPECT_NE(b.invalid_reason.find("port 4 is stuck"), std::string::npos) << b.invalid_reason;
}

TEST(WakeFit, DetectionThresholdHasItsFalseAlarmRate) {
  // P(D > t) = 0.25 exp(-t/2) + 0.5 erfc(sqrt(t/2)) for two one-sided standard normals.
  for (double alpha : {0.01, 0.001}) {
    const double t = wake::detection_threshold(alpha);
    EXPECT_NEAR(0.25 * std::exp(-0.5 * t) + 0.5 * std::erfc(std::sqrt(0.5 * t)), alpha, 1e-9);
  }
  EXPECT_GT(wake::detection_threshold(0.001), wake::detection_threshold(0.01));
}

TEST(WakeFit, ChiSquareSurvivalHasItsTabulatedQuantiles) {
  // The 95 % and 99.9 % quantiles of chi-square with 1, 2 and 3 degrees of freedom.
  const double q95[3] = {3.841459, 5.991465, 7.814728}, q999[3] = {10.827566, 13.815511, 16.266236};
  for (int k = 1; k <= 3; ++k) {
    EXPECT_NEAR(wake::chi2_survival(q95[k - 1], k), 0.05, 1e-6) << k;
    EXPECT_NEAR(wake::chi2_survival(q999[k - 1], k), 0.001, 1e-7) << k;
  }
  EXPECT_EQ(wake::chi2_survival(0.0, 3), 1.0);
  // Three one-sided z-scores: the binomial mixture 3/8 chi2_1 + 3/8 chi2_2 + 1/8 chi2_3.
  const double t = wake::detection_threshold(0.001, 3);
  EXPECT_NEAR((3 * wake::chi2_survival(t, 1) + 3 * wake::chi2_survival(t, 2) + wake::chi2_survival(t, 3)) / 8, 0.001,
              1e-9);
  EXPECT_GT(t, wake::detection_threshold(0.001, 2));
}

// The still-water noise of synthetic_window, as fit() measures it: robust_noise over many windows.
WakeNoise synthetic_noise(const SensorRig& rig) {
  std::vector<wake::WindowFeatures> still;
  for (unsigned long long seed = 100; seed < 160; ++seed) {
    wake::WindowFeatures f;
    const PressureWindow w{synthetic_window(rig, nullptr, seed), 0.5, 31.5};
    EXPECT_EQ(wake::window_features(w, rig.pressure_ports.size(), WakeFitOptions{}, f), "");
    still.push_back(f);
  }
  return wake::robust_noise(still);
}

TEST(WakeFit, TheVarianceTermDetectsALoadChangingThroughTheWindowThatTheDifferencesMiss) {
  // Every port's load steps by 4 Pa halfway through the window, the window's mean unchanged (a
  // far leader's wake arriving raises the mean too; here only the variance term can see it).
  // The consecutive differences see one jump among 63; the variance about the mean sees the step.
  const SensorRig rig = SensorRig::paper_default();
  WakeFitOptions with = matched_options(), without = matched_options();
  with.noise = without.noise = synthetic_noise(rig);
  with.detection_variance = true;
  const WakeFitEstimator on("on", with, rig), off("off", without, rig);
  int detected_on = 0, detected_off = 0, false_alarms = 0;
  for (unsigned long long seed = 1; seed <= 40; ++seed) {
    Eigen::MatrixXd p = synthetic_window(rig, nullptr, seed);
    const PressureWindow still{p, 0.5, 31.5};
    false_alarms += on.detection_statistic(still) >= on.detection_threshold();
    p.leftCols(32).array() -= 2.0;
    p.rightCols(32).array() += 2.0;
    const PressureWindow rising{p, 0.5, 31.5};
    detected_on += on.detection_statistic(rising) >= on.detection_threshold();
    detected_off += off.detection_statistic(rising) >= off.detection_threshold();
  }
  EXPECT_GE(detected_on, 36);
  EXPECT_LE(detected_off, 4);
  EXPECT_LE(false_alarms, 1);
  EXPECT_GT(on.detection_threshold(), off.detection_threshold());  // three z-scores, not two
}

TEST(WakeFit, CloneGivesTheSameEstimate) {
  const SensorRig rig = SensorRig::paper_default();
  WakeFitEstimator est("wf", matched_options(), rig);
  const auto copy = est.clone();
  ASSERT_NE(copy, nullptr);
  const TestLeader leader{1.0, 0.8, true, true};
  const Observation obs = observation(synthetic_window(rig, &leader, 9));
  const Estimate a = est.estimate(obs), b = copy->estimate(obs);
  ASSERT_TRUE(a.valid);
  EXPECT_EQ(a.position_world_m, b.position_world_m);
  EXPECT_EQ(copy->name(), "wf");
}

// A training split made with the test's jet: fit() recovers a model that localizes a leader
// it was not shown.
class SyntheticSource : public LabelledSource {
 public:
  explicit SyntheticSource(const SensorRig& rig) : rig_(rig) {}
  std::size_t size() const override { return 6 * 3 * 4; }
  void for_each(const Visitor& visit) const override {
    unsigned long long seed = 100;
    for (double x : {0.8, 1.0, 1.2})
      for (double y : {0.7, 0.9, 1.7})
        for (int d = 0; d < 3; ++d)
          for (int frame = 0; frame < 4; ++frame) {
            const double heading = (d == 0 ? 1 : d == 2 ? -1 : 0) * 45.0 * M_PI / 180.0;
            const TestLeader leader{x, y, d != 0, d != 2, heading};
            Observation obs = observation(synthetic_window(rig_, &leader, ++seed));
            obs.source = "case" + std::to_string(static_cast<int>(x * 10)) + std::to_string(static_cast<int>(y * 10)) +
                         std::to_string(d);
            visit(obs, GroundTruth{x, y, heading, static_cast<Direction>(d)});
          }
  }

 private:
  const SensorRig& rig_;
};

TEST(WakeFit, FitCalibratesOnATrainingSplit) {
  const SensorRig rig = SensorRig::paper_default();
  WakeFitOptions o;  // generic starting values, far from the test's jet
  o.calibration_stride = 1;
  WakeFitEstimator est("wake_fit", o, rig);
  est.fit(SyntheticSource(rig));
  const auto& c = est.calibrated();
  EXPECT_NEAR(c.noise.still_fluct_pa, 2.8, 0.4);
  EXPECT_GT(c.covariance_scale, 0.0);
  EXPECT_GT(c.temperature, 0.0);
  const TestLeader leader{1.0, 0.8, true, true};
  const Estimate e = est.estimate(observation(synthetic_window(rig, &leader, 77)));
  ASSERT_TRUE(e.valid) << e.invalid_reason;
  EXPECT_EQ(e.direction(), Direction::kStraight);
  EXPECT_LT((e.position_world_m - Eigen::Vector2d(1.0, 0.8)).norm(), 0.1);
}

TEST(WakeFit, FitCalibratesAMixtureComponentPerTrainingLocation) {
  const SensorRig rig = SensorRig::paper_default();
  WakeFitOptions o;
  o.calibration_stride = 1;
  WakeFitEstimator est("wake_fit", o, rig);
  est.fit(SyntheticSource(rig));
  const auto& c = est.calibrated();
  ASSERT_FALSE(c.location_priors.empty());
  std::array<double, 3> weight = {0.0, 0.0, 0.0};
  for (const auto& lp : c.location_priors) {
    ASSERT_TRUE(lp.direction >= 0 && lp.direction <= 2);
    weight[static_cast<std::size_t>(lp.direction)] += lp.weight;
    // At one of the training locations; a static leader has no spread: the floor is the SD.
    const double x = lp.position.mean_m[0], y = lp.position.mean_m[1];
    EXPECT_TRUE(std::abs(x - 0.8) < 1e-9 || std::abs(x - 1.0) < 1e-9 || std::abs(x - 1.2) < 1e-9) << x;
    EXPECT_TRUE(std::abs(y - 0.7) < 1e-9 || std::abs(y - 0.9) < 1e-9 || std::abs(y - 1.7) < 1e-9) << y;
    EXPECT_NEAR(lp.position.sd_m[0], o.location_prior_floor_m, 1e-12);
    EXPECT_NEAR(lp.position.sd_m[1], o.location_prior_floor_m, 1e-12);
  }
  for (double w : weight) EXPECT_TRUE(w == 0.0 || std::abs(w - 1.0) < 1e-12) << w;
  // Each component remembers its location's pattern beyond the jet model, one value per port.
  for (const auto& lp : c.location_priors) {
    ASSERT_EQ(lp.mean_offset_pa.size(), rig.pressure_ports.size());
    ASSERT_EQ(lp.fluct_offset_pa.size(), rig.pressure_ports.size());
    for (double v : lp.mean_offset_pa) EXPECT_TRUE(std::isfinite(v));
  }
  // The temperature and the covariance scale were calibrated without each window's own location,
  // and so was the bound on how badly a wake may fit.
  EXPECT_GT(c.temperature, 0.0);
  EXPECT_GT(c.covariance_scale, 0.0);
  EXPECT_TRUE(std::isfinite(c.fit_gate_residual));
  EXPECT_GT(c.fit_gate_residual, 0.0);
  o.location_offsets = false;
  WakeFitEstimator plain("wake_fit", o, rig);
  plain.fit(SyntheticSource(rig));
  for (const auto& lp : plain.calibrated().location_priors) EXPECT_TRUE(lp.mean_offset_pa.empty());
  // Without the mixture, fit() leaves none (and the single priors do the work).
  o.location_mixture = false;
  WakeFitEstimator single("wake_fit", o, rig);
  single.fit(SyntheticSource(rig));
  EXPECT_TRUE(single.calibrated().location_priors.empty());
}

TEST(WakeFit, ALocationMixtureSumsTheEvidenceOfItsComponents) {
  const SensorRig rig = SensorRig::paper_default();
  const TestLeader leader{1.0, 0.75, true, true};
  const PressureWindow window = *observation(synthetic_window(rig, &leader, 9)).pressure;
  WakePositionPrior at_truth, far;
  at_truth.mean_m = {1.0, 0.75};
  far.mean_m = {1.0, 2.1};
  at_truth.sd_m = far.sd_m = {0.05, 0.05};
  WakeFitOptions single = matched_options();
  single.prior_straight = at_truth;
  const WakeHypothesisFit ref = WakeFitEstimator("wf", single, rig).fit_hypothesis(window, 1);
  ASSERT_TRUE(ref.ok);
  const auto fit_with = [&](std::vector<WakeLocationPrior> components) {
    WakeFitOptions o = matched_options();
    o.novel_location_weight = 0.0;
    o.location_priors = std::move(components);
    return WakeFitEstimator("wf", o, rig).fit_hypothesis(window, 1);
  };
  // One component of weight 1, or the same one twice at half weight each: the single prior.
  for (const auto& components : {std::vector<WakeLocationPrior>{{1, at_truth, 1.0}},
                                 std::vector<WakeLocationPrior>{{1, at_truth, 0.5}, {1, at_truth, 0.5}}}) {
    const WakeHypothesisFit m = fit_with(components);
    ASSERT_TRUE(m.ok);
    EXPECT_NEAR(m.cost, ref.cost, 1e-9);
    EXPECT_NEAR(m.pose[0], ref.pose[0], 1e-9);
    EXPECT_NEAR(m.pose[1], ref.pose[1], 1e-9);
    EXPECT_NEAR((m.covariance_m2 - ref.covariance_m2).norm(), 0.0, 1e-9);
  }
  // Half the weight on a location that explains nothing costs log 2; another action's
  // components take no part.
  const WakeHypothesisFit half = fit_with({{1, at_truth, 0.5}, {1, far, 0.5}, {0, far, 1.0}});
  ASSERT_TRUE(half.ok);
  EXPECT_NEAR(half.cost, ref.cost + std::log(2.0), 1e-6);
  EXPECT_NEAR(half.pose[0], ref.pose[0], 1e-6);
  EXPECT_NEAR(half.pose[1], ref.pose[1], 1e-6);
}

TEST(WakeFit, AComponentsOffsetsAreWhatItsModelAddsToTheJet) {
  // Data that read the component's offsets more than the fixture's window fit that component
  // exactly as the fixture's window fits the same component without offsets.
  Fixture fx;
  WakePositionPrior at;
  at.mean_m = {1.02, 0.75};
  at.sd_m = {0.05, 0.05};
  WakeLocationPrior plain{1, at, 1.0};
  WakeLocationPrior offset = plain;
  wake::FrameData shifted = fx.f;
  for (Eigen::Index k = 0; k < fx.f.mean_pa.size(); ++k) {
    // A checkerboard no jet makes: +-4 Pa on the means, +-0.5 Pa on the fluctuations.
    const double sign = k % 2 == 0 ? 1.0 : -1.0;
    offset.mean_offset_pa.push_back(4.0 * sign);
    offset.fluct_offset_pa.push_back(0.5 * sign);
    shifted.mean_pa[k] += offset.mean_offset_pa.back();
    shifted.fluct_pa[k] += offset.fluct_offset_pa.back();
  }
  WakeFitOptions a = fx.o, b = fx.o;
  a.novel_location_weight = b.novel_location_weight = 0.0;
  a.location_priors = {plain};
  b.location_priors = {offset};
  const WakeHypothesisFit ref = wake::fit_hypothesis(fx.g, fx.f, fx.c.data(), 1, a);
  const WakeHypothesisFit got = wake::fit_hypothesis(fx.g, shifted, fx.c.data(), 1, b);
  ASSERT_TRUE(ref.ok && got.ok);
  EXPECT_NEAR(got.cost, ref.cost, 1e-9);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(got.pose[i], ref.pose[i], 1e-9);
  // Without the offsets the shifted data fit otherwise: the equality above is the offsets' doing.
  EXPECT_GT(std::abs(wake::fit_hypothesis(fx.g, shifted, fx.c.data(), 1, a).cost - ref.cost), 0.1);
}

// ---------------------------------------------------------------- options

// fit() calibrates on the training windows a detector at calibration_false_alarm passes,
// whatever detection_false_alarm estimates are decided with: a looser detector does not change
// what was learned from confident wakes, while calibrating at the looser rate does (the
// synthetic split has windows between the two thresholds).
TEST(WakeFit, ALooserDetectorCalibratesOnTheSameConfidentWindows) {
  const SensorRig rig = SensorRig::paper_default();
  WakeFitOptions strict;
  strict.calibration_stride = 1;
  WakeFitOptions loose = strict, loose_calibration = strict;
  loose.detection_false_alarm = loose_calibration.detection_false_alarm = 0.3;
  loose_calibration.calibration_false_alarm = 0.3;
  WakeFitEstimator a("wake_fit", strict, rig), b("wake_fit", loose, rig), c("wake_fit", loose_calibration, rig);
  for (WakeFitEstimator* e : {&a, &b, &c}) e->fit(SyntheticSource(rig));
  EXPECT_EQ(a.calibrated().temperature, b.calibrated().temperature);
  EXPECT_EQ(a.calibrated().covariance_scale, b.calibrated().covariance_scale);
  EXPECT_EQ(a.calibrated().fit_gate_residual, b.calibrated().fit_gate_residual);
  EXPECT_EQ(a.calibrated().location_priors.size(), b.calibrated().location_priors.size());
  EXPECT_EQ(b.calibrated().detection_false_alarm, 0.3);
  EXPECT_TRUE(a.calibrated().temperature != c.calibrated().temperature ||
              a.calibrated().covariance_scale != c.calibrated().covariance_scale ||
              a.calibrated().location_priors.size() != c.calibrated().location_priors.size());
}

TEST(WakeFitOptions, ValidationListsEveryProblemAtOnce) {
  WakeFitOptions o;
  o.jet.spread_rate = -1;
  o.noise.still_fluct_pa = 0;
  o.thruster_spacing_m = 0;
  o.search_x_m = {1.5, 0.5};
  o.min_samples = 1;
  o.detection_false_alarm = 0.9;
  o.prior_left.sd_m = {0.0, 1.0};
  o.jet_calibration_range_m = 0.0;
  o.location_priors.push_back(WakeLocationPrior{3, WakePositionPrior{}, 0.0, {1.0}, {}});
  o.novel_location_weight = 1.0;
  o.component_prune_cost = std::nan("");
  o.fit_gate_factor = -1.0;
  o.calibration_false_alarm = 0.0;
  const auto problems = o.validate();
  std::vector<std::string> keys;
  for (const auto& p : problems) keys.push_back(p.key);
  for (const char* k : {"jet.spread_rate", "noise.still_fluct_pa", "thruster_spacing_m", "search_x_m", "min_samples",
                        "detection_false_alarm", "prior_left.sd_m", "jet_calibration_range_m",
                        "location_priors[0].direction", "location_priors[0].weight", "location_priors[0].fluct_offset_pa",
                        "novel_location_weight", "component_prune_cost", "fit_gate_factor", "calibration_false_alarm"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  EXPECT_EQ(problems.size(), 15u);
  // Offsets for another number of ports than the rig has are refused when the estimator is built.
  WakeFitOptions wrong;
  wrong.location_priors.push_back(WakeLocationPrior{1, WakePositionPrior{}, 1.0, {1.0, 2.0}, {0.0, 0.0}});
  EXPECT_TRUE(wrong.validate().empty());
  EXPECT_THROW(WakeFitEstimator("wf", wrong, SensorRig::paper_default()), ConfigError);
  EXPECT_TRUE(WakeFitOptions{}.validate().empty());
}

TEST(WakeFitOptions, RegistryBuildsItAndRejectsUnknownKeys) {
  EstimatorRegistry registry;
  register_geometry_estimators(registry);
  ASSERT_TRUE(registry.contains("wake_fit"));
  const SensorRig rig = SensorRig::paper_default();
  const auto est = registry.create(config::load_string("{type: wake_fit, name: wf, temperature: 2.0}", "t"), rig, "t");
  EXPECT_EQ(est->name(), "wf");
  EXPECT_EQ(est->fit_modalities(), Modalities(Modality::kPressure));
  EXPECT_THROW(registry.create(config::load_string("{type: wake_fit, temprature: 2.0}", "t"), rig, "t"), ConfigError);
  EXPECT_THROW(registry.create(config::load_string("{type: wake_fit, min_samples: 0, temperature: -1}", "t"), rig, "t"),
               ConfigError);
  // A mixture prior written by hand (or saved from a fit) reads back; a bad component is named.
  const char* mixture =
      "{type: wake_fit, calibrate: false, location_priors: [{direction: 0, position: {mean_m: [0.8, 0.7], "
      "sd_m: [0.05, 0.05]}, weight: 1.0}]}";
  EXPECT_NE(registry.create(config::load_string(mixture, "t"), rig, "t"), nullptr);
  try {
    registry.create(config::load_string("{type: wake_fit, location_priors: [{direction: 5, weight: 2}]}", "t"), rig, "t");
    ADD_FAILURE() << "a bad component was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("location_priors[0].direction"), std::string::npos) << what;
    EXPECT_NE(what.find("location_priors[0].weight"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace trifuse::geometry
