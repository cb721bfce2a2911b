// KalmanFusion and its ConstantVelocityFilter: tracking at constant velocity and the timeouts.
#include <gtest/gtest.h>

#include "fusion/persistent_error.hpp"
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

// Over a fusion of an acoustic and a pressure member, only the acoustic one seeing the target:
// the update came from the rangers alone, so it times out after 1 s, not the pressure's 3 s.
TEST(KalmanFusion, TheTimeoutIsThatOfTheModalitiesTheMembersEstimateCameFrom) {
  static EstimatorRegistry reg = testing::make_registry();
  script()["sonar"] = {{testing::key(0.0), valid_at(1.0, 2.0, 0.02)}, {testing::key(5.0), valid_at(1.0, 2.0, 0.02)}};
  script()["wake"] = {{testing::key(5.0), valid_at(1.0, 2.01, 0.02)}};
  auto kf = reg.create(config::load_string("type: kalman\nmember: {type: covariance_weighted, members: "
                                           "[{type: scripted, name: sonar, needs: acoustic}, {type: scripted, name: wake, needs: pressure}]}\n"
                                           "timeouts: {camera_s: 0.5, acoustic_s: 1.0, pressure_s: 3.0}\n", "k.yaml"),
                       SensorRig::paper_default(), "k.yaml");
  kf->reset();
  const Estimate first = kf->estimate(obs_at(0.0, true, true));
  ASSERT_TRUE(first.valid) << first.invalid_reason;
  EXPECT_EQ(first.modalities, Modalities(Modality::kAcoustic)) << first.modalities.to_string();
  EXPECT_TRUE(kf->estimate(obs_at(1.0, true, true)).valid);
  EXPECT_FALSE(kf->estimate(obs_at(1.5, true, true)).valid);
  // Both members at t = 5: the pressure member fed the update, so it lasts 3 s.
  const Estimate both = kf->estimate(obs_at(5.0, true, true));
  ASSERT_TRUE(both.valid) << both.invalid_reason;
  EXPECT_EQ(both.modalities, Modality::kAcoustic | Modality::kPressure) << both.modalities.to_string();
  EXPECT_TRUE(kf->estimate(obs_at(7.5, true, true)).valid);
  EXPECT_FALSE(kf->estimate(obs_at(8.5, true, true)).valid);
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
  o.error_correlation.fraction = 0.95;
  o.error_correlation.time_s = 0;
  o.error_correlation.frames_per_sequence = 1;  // no within-sequence spread
  o.coverage_calibration.scale = 0;
  o.coverage_calibration.max_scale = 0.5;  // below min_scale
  const auto p = o.validate();
  ASSERT_EQ(p.size(), 11u);  // member missing, accel, stay, timeout, window, max_scale, fraction, frames, time, scale x2
  EXPECT_EQ(p[0].key, "member");
  EXPECT_EQ(p[4].key, "adaptive_noise.window");
  EXPECT_EQ(p[5].key, "adaptive_noise.max_scale");
  EXPECT_EQ(p[6].key, "error_correlation.fraction");
  EXPECT_EQ(p[7].key, "error_correlation.frames_per_sequence");
  EXPECT_EQ(p[8].key, "error_correlation.time_s");
  EXPECT_EQ(p[9].key, "coverage_calibration.scale");
  EXPECT_EQ(p[10].key, "coverage_calibration.max_scale");
}

// Sequences of a static target whose member is honest about its total error, but 70 % of that
// error is a bias drawn once per sequence: frames cannot average it away. Returns the coverage of
// the filter's 95 % ellipse over frames 10..39 of 150 sequences.
double coverage_with_persistent_error(double bias_fraction) {
  Noise n;
  const double sd = 0.04, rho = 0.7;
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * sd * sd;
  ConstantVelocityFilter f({0.01, 0.05, 1e6, 0, 1.0, 100.0, bias_fraction, 1000.0});
  int covered = 0, counted = 0;
  for (int seq = 0; seq < 150; ++seq) {
    f.reset();
    const Eigen::Vector2d truth(1.0, 1.5);
    const Eigen::Vector2d bias = std::sqrt(rho) * sd * Eigen::Vector2d(n.normal(), n.normal());
    for (int k = 0; k < 40; ++k) {
      const double t = 0.25 * k;
      const Eigen::Vector2d z = truth + bias + std::sqrt(1 - rho) * sd * Eigen::Vector2d(n.normal(), n.normal());
      if (!f.initialized()) {
        f.initialize(t, z, R);
      } else {
        f.predict(t);
        f.update(z, R);
      }
      if (k < 10) continue;
      const Eigen::Vector2d r = f.position_m() - truth;
      ++counted;
      covered += r.dot(f.position_covariance_m2().inverse() * r) <= 5.991 ? 1 : 0;
    }
  }
  return static_cast<double>(covered) / counted;
}

TEST(ConstantVelocityFilter, ABiasThatPersistsOverASequenceKeepsItsCoverageHonest) {
  const double white = coverage_with_persistent_error(0.0), biased = coverage_with_persistent_error(0.7);
  EXPECT_LT(white, 0.6) << "a filter that takes the errors as white averages the bias as noise";
  EXPECT_GE(biased, 0.9) << "white model: " << white;
  EXPECT_LE(biased, 0.99);
}

TEST(ConstantVelocityFilter, WithoutABiasFractionTheBiasStaysZero) {
  ConstantVelocityFilter f({0.01, 0.2, 13.82});
  f.initialize(0.0, Eigen::Vector2d(1, 2), Eigen::Matrix2d::Identity() * 1e-3);
  f.predict(1.0);
  f.update(Eigen::Vector2d(1.1, 2.0), Eigen::Matrix2d::Identity() * 1e-3);
  EXPECT_EQ(f.bias_m(), Eigen::Vector2d::Zero());
  const Eigen::Matrix2d bias_cov = f.covariance().bottomRightCorner<2, 2>();
  EXPECT_EQ(bias_cov, Eigen::Matrix2d::Zero());
}

// Labelled sequences of a static target at the origin, two frames a second.
class Sequences : public LabelledSource {
 public:
  Sequences(int sequences, int frames) : sequences_(sequences), frames_(frames) {}
  std::size_t size() const override { return static_cast<std::size_t>(sequences_ * frames_); }
  void for_each(const Visitor& visit) const override {
    for (int s = 0; s < sequences_; ++s)
      for (int k = 0; k < frames_; ++k) {
        Observation o = obs_at(0.5 * k);
        o.source = "case" + std::to_string(s);
        visit(o, GroundTruth{});
      }
  }

 private:
  int sequences_, frames_;
};

// Estimates the origin with an error of SD 3 cm (claimed honestly), `rho` of whose variance is a
// bias fixed per sequence (by the source's name).
class PersistentlyWrong : public Estimator {
 public:
  explicit PersistentlyWrong(double rho) : rho_(rho) {}
  std::string name() const override { return "persistently_wrong"; }
  Modalities required() const override { return {}; }
  std::unique_ptr<Estimator> clone() const override { return std::make_unique<PersistentlyWrong>(*this); }
  void reset() override { bias_set_ = false; }
  int calls = 0;  ///< estimates made

 protected:
  Estimate estimate_impl(const Observation&) override {
    ++calls;
    if (!bias_set_) bias_ = std::sqrt(rho_) * kSd * Eigen::Vector2d(noise_.normal(), noise_.normal()), bias_set_ = true;
    Estimate e;
    e.valid = true;
    e.position_world_m = bias_ + std::sqrt(1 - rho_) * kSd * Eigen::Vector2d(noise_.normal(), noise_.normal());
    e.covariance_m2 = Eigen::Matrix2d::Identity() * kSd * kSd;
    return e;
  }

 private:
  static constexpr double kSd = 0.03;
  double rho_;
  Noise noise_;
  Eigen::Vector2d bias_ = Eigen::Vector2d::Zero();
  bool bias_set_ = false;
};

TEST(PersistentErrorFraction, MeasuresTheShareOfTheErrorCommonToASequence) {
  const Sequences train(200, 20);
  for (double rho : {0.0, 0.4, 0.8}) {
    PersistentlyWrong e(rho);
    EXPECT_NEAR(persistent_error_fraction(e, train), rho, 0.08) << rho;
  }
  PersistentlyWrong e(0.5);
  EXPECT_EQ(persistent_error_fraction(e, Sequences(1, 20)), 0.0) << "one sequence says nothing of the between part";
}

TEST(PersistentErrorFraction, OnTheFirstFramesOfEachSequenceEstimatesOnlyThoseAndMeasuresTheSame) {
  PersistentlyWrong e(0.6);
  EXPECT_NEAR(persistent_error_fraction(e, Sequences(200, 20), 5), 0.6, 0.08);
  EXPECT_EQ(e.calls, 200 * 5);
}

// Sequences of a static target seen by the scripted member "m", which says (1, 2) at every
// frame and claims 1 cm; the truth is off by a bias of SD `sd_m` drawn once per sequence.
class BiasedSequences : public LabelledSource {
 public:
  BiasedSequences(int sequences, int frames, double sd_m, std::uint64_t seed) : frames_(frames) {
    Noise n{seed};
    for (int s = 0; s < sequences; ++s) truths_.push_back({1.0 + sd_m * n.normal(), 2.0 + sd_m * n.normal()});
  }
  std::size_t size() const override { return truths_.size() * static_cast<std::size_t>(frames_); }
  void for_each(const Visitor& visit) const override {
    for (std::size_t s = 0; s < truths_.size(); ++s)
      for (int k = 0; k < frames_; ++k) {
        Observation o = obs_at(0.25 * k);
        o.source = "case" + std::to_string(s);
        GroundTruth g;
        g.x_m = truths_[s].x();
        g.y_m = truths_[s].y();
        visit(o, g);
      }
  }

 private:
  int frames_;
  std::vector<Eigen::Vector2d> truths_;
};

// The share of `kf`'s estimates over `test`'s sequences whose 95 % ellipse holds the truth.
double coverage_over(Estimator& kf, const LabelledSource& test) {
  int covered = 0, counted = 0;
  std::string current;
  test.for_each([&](const Observation& o, const GroundTruth& g) {
    if (o.source != current) kf.reset(), current = o.source;
    const Estimate e = kf.estimate(o);
    if (!e.valid) return;
    const Eigen::Vector2d r = e.position_world_m - Eigen::Vector2d(g.x_m, g.y_m);
    ++counted;
    covered += r.dot(e.covariance_m2.inverse() * r) <= 5.991 ? 1 : 0;
  });
  return counted ? static_cast<double>(covered) / counted : 0.0;
}

void script_the_steady_member() {
  auto& s = script()["m"];
  s.clear();
  for (int k = 0; k < 12; ++k) s[testing::key(0.25 * k)] = valid_at(1.0, 2.0, 0.01);
}

// The member claims 1 cm and is off by 3 cm: fit() measures on the training sequences the scale
// that makes the filter's ellipses honest, and fresh sequences are then covered about 95 %.
TEST(KalmanFusion, CalibratesItsCoverageOnTheTrainingSequences) {
  script_the_steady_member();
  const BiasedSequences train(300, 12, 0.03, 7), test(300, 12, 0.03, 99);
  auto fixed = make_kalman("coverage_calibration: {calibrate: false}\n");
  fixed->fit(train);
  const double before = coverage_over(*fixed, test);
  auto kf = make_kalman();
  kf->fit(train);
  const double after = coverage_over(*kf, test);
  const auto* k = dynamic_cast<const KalmanFusion*>(kf.get());
  ASSERT_NE(k, nullptr);
  EXPECT_LT(before, 0.6);
  EXPECT_GE(after, 0.9) << "scale " << k->coverage_scale() << ", uncalibrated " << before;
  EXPECT_LE(after, 0.99) << "scale " << k->coverage_scale();
  EXPECT_GT(k->coverage_scale(), 3.0);
  EXPECT_EQ(dynamic_cast<const KalmanFusion*>(fixed.get())->coverage_scale(), 1.0);
}

TEST(KalmanFusion, TheCalibratedScaleStaysWithinItsBoundsAndFewEstimatesKeepOne) {
  script_the_steady_member();
  auto capped = make_kalman("coverage_calibration: {max_scale: 2.0}\n");
  capped->fit(BiasedSequences(300, 12, 0.03, 7));
  EXPECT_DOUBLE_EQ(dynamic_cast<const KalmanFusion*>(capped.get())->coverage_scale(), 2.0);
  auto few = make_kalman();
  few->fit(BiasedSequences(1, 12, 0.03, 7));  // 12 estimates: too few to measure a 95 % point
  EXPECT_DOUBLE_EQ(dynamic_cast<const KalmanFusion*>(few.get())->coverage_scale(), 1.0);
}

// The member's error is the same at every frame of a sequence: a filter asked to measure the
// persistent share finds all of it (clamped to 0.9); by default the fraction stays 0.
TEST(KalmanFusion, MeasuresThePersistentErrorFractionOnlyWhenAskedTo) {
  script_the_steady_member();
  const BiasedSequences train(100, 12, 0.03, 7);
  auto asked = make_kalman("error_correlation: {calibrate: true}\n");
  asked->fit(train);
  EXPECT_NEAR(dynamic_cast<const KalmanFusion*>(asked.get())->error_correlation_fraction(), 0.9, 1e-9);
  auto plain = make_kalman();
  plain->fit(train);
  EXPECT_EQ(dynamic_cast<const KalmanFusion*>(plain.get())->error_correlation_fraction(), 0.0);
}

}  // namespace
}  // namespace trifuse::fusion
