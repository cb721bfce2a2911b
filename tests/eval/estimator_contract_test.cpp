// The Estimator contract, checked once for every registered estimator type (built with its
// default options on the paper rig): broken or missing inputs give an invalid estimate with a
// reason, never an exception or a crash; a valid estimate carries a finite, symmetric
// positive-definite covariance that the estimator set, and direction probabilities that sum
// to one. Internal errors (an exception the base class caught) count as failures. An input that
// is broken (not merely degraded) in a modality an estimator requires gives an invalid estimate
// coded kBadInput; observation times that go backwards follow the contract of estimator.hpp.
#include <gtest/gtest.h>

#include <functional>
#include <optional>

#include <opencv2/core.hpp>

#include "eval_fixtures.hpp"
#include "registered_estimators.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/data/dataset_source.hpp"

namespace trifuse::eval {
namespace {

using testing::registered_types;

class EstimatorContract : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Estimator> make() const { return testing::make_registered(GetParam(), rig_); }
  // A plausible observation: a mid-grey textured pair, four ranges, a quiet pressure window.
  Observation plausible() const {
    Observation o;
    o.t_s = 70.0;
    cv::Mat left(rig_.camera.intrinsics.height_px, rig_.camera.intrinsics.width_px, CV_8UC3);
    cv::randu(left, cv::Scalar::all(60), cv::Scalar::all(160));
    o.stereo = StereoImages{left, left.clone()};
    o.ranges = RangeReadings{Eigen::Vector4d(1.40, 1.38, 1.38, 1.41), Eigen::Vector4d::Zero()};
    o.pressure = PressureWindow{Eigen::MatrixXd::Zero(9, 64), 0.5, 70.0};
    return o;
  }
  void expect_honest(const Estimate& e, const std::string& what) const {
    EXPECT_FALSE(e.internal_error()) << GetParam() << " on " << what << ": " << e.invalid_reason;
    EXPECT_NE(e.invalid_reason.rfind("estimator failed", 0), 0u) << GetParam() << " on " << what << ": " << e.invalid_reason;
    EXPECT_EQ(e.valid, e.reason == InvalidReason::kNone) << GetParam() << " on " << what << ": " << to_string(e.reason);
    if (!e.valid) {
      EXPECT_FALSE(e.invalid_reason.empty()) << GetParam() << " on " << what;
      return;
    }
    const Eigen::Matrix2d& C = e.covariance_m2;
    ASSERT_TRUE(C.allFinite()) << GetParam() << " on " << what << ": a valid estimate must set its covariance";
    EXPECT_NEAR(C(0, 1), C(1, 0), 1e-12 * (C(0, 0) + C(1, 1)));
    EXPECT_GT(C(0, 0), 0.0);
    EXPECT_GT(C.determinant(), 0.0);
    EXPECT_TRUE(e.position_world_m.allFinite());
    EXPECT_FALSE(e.modalities.empty()) << GetParam() << " on " << what << ": a valid estimate names its modalities";
    EXPECT_NEAR(e.direction_prob[0] + e.direction_prob[1] + e.direction_prob[2], 1.0, 1e-9);
    EXPECT_GE(e.d, 0.0);
    EXPECT_LE(e.d, 1.0);
  }
  SensorRig rig_ = SensorRig::paper_default();
};

TEST_P(EstimatorContract, EmptyObservationIsInvalidWithAReason) {
  auto e = make();
  const Estimate est = e->estimate(Observation{});
  if (e->required().empty()) {
    expect_honest(est, "an empty observation");
  } else {
    EXPECT_FALSE(est.valid);
    EXPECT_EQ(est.reason, InvalidReason::kMissingModality) << est.invalid_reason;
    EXPECT_NE(est.invalid_reason.find("missing modality"), std::string::npos) << est.invalid_reason;
  }
}

// One mutation of the plausible observation. `broken` names the modality it breaks beyond use
// (an estimator that requires it must answer kBadInput); degraded inputs (NaN ranges mean no
// echo, a black image, a huge wake) and broken inputs of other modalities need only honesty.
struct Mutation {
  std::string what;
  std::optional<Modality> broken;
  std::function<void(Observation&)> mutate;
};

std::vector<Mutation> mutations() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto cam = Modality::kCamera, ac = Modality::kAcoustic, pr = Modality::kPressure;
  const auto images = [](int rows, int cols, int type) {
    return StereoImages{cv::Mat(rows, cols, type, cv::Scalar::all(90)), cv::Mat(rows, cols, type, cv::Scalar::all(90))};
  };
  return {
      {"plausible input", std::nullopt, [](Observation&) {}},
      {"NaN ranges", std::nullopt, [=](Observation& o) { o.ranges->range_m.setConstant(nan); }},
      {"infinite ranges", ac, [=](Observation& o) { o.ranges->range_m.setConstant(inf); }},
      {"negative ranges", ac, [=](Observation& o) { o.ranges->range_m.setConstant(-1.0); }},
      {"three ranges for four rangers", ac, [=](Observation& o) { o.ranges->range_m = Eigen::Vector3d(1, 1, 1); }},
      {"five ranges for four rangers", ac, [=](Observation& o) { o.ranges->range_m = Eigen::VectorXd::Constant(5, 1.4); }},
      {"no ranges at all", ac, [=](Observation& o) { o.ranges->range_m.resize(0); }},
      {"three ages for four ranges", ac, [=](Observation& o) { o.ranges->age_s = Eigen::Vector3d::Zero(); }},
      {"negative reading ages", ac, [=](Observation& o) { o.ranges->age_s.setConstant(-0.1); }},
      {"infinite reading ages", ac, [=](Observation& o) { o.ranges->age_s.setConstant(inf); }},
      // Previous pings are optional input; an estimator that reads them must refuse malformed ones.
      {"previous pings agreeing with the latest", std::nullopt, [=](Observation& o) {
         o.ranges->previous_range_m = o.ranges->range_m.replicate(1, 2);
         o.ranges->previous_age_s = Eigen::MatrixXd::Constant(o.ranges->range_m.size(), 2, 0.1);
       }},
      {"previous pings for three of four rangers", std::nullopt, [=](Observation& o) {
         o.ranges->previous_range_m = Eigen::MatrixXd::Constant(3, 2, 1.0);
         o.ranges->previous_age_s = Eigen::MatrixXd::Constant(3, 2, 0.1);
       }},
      {"infinite previous pings", std::nullopt, [=](Observation& o) {
         o.ranges->previous_range_m = Eigen::MatrixXd::Constant(o.ranges->range_m.size(), 2, inf);
         o.ranges->previous_age_s = Eigen::MatrixXd::Constant(o.ranges->range_m.size(), 2, 0.1);
       }},
      {"empty images", cam, [=](Observation& o) { o.stereo = StereoImages{cv::Mat(), cv::Mat()}; }},
      {"small images", cam, [=](Observation& o) { o.stereo = StereoImages{cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(9)), cv::Mat(10, 10, CV_8UC3)}; }},
      {"images twice the rig's size (the intrinsics scale)", std::nullopt, [=](Observation& o) { o.stereo = images(480, 640, CV_8UC3); }},
      {"square images for a 4:3 rig", cam, [=](Observation& o) { o.stereo = images(240, 240, CV_8UC3); }},
      {"float images", cam, [=](Observation& o) { o.stereo = images(240, 320, CV_32FC3); }},
      {"16-bit images", cam, [=](Observation& o) { o.stereo = images(240, 320, CV_16UC3); }},
      {"grey images", cam, [=](Observation& o) { o.stereo = images(240, 320, CV_8UC1); }},
      {"four-channel images", cam, [=](Observation& o) { o.stereo = images(240, 320, CV_8UC4); }},
      {"left and right of different sizes", cam, [=](Observation& o) { o.stereo->right = cv::Mat(120, 160, CV_8UC3); }},
      {"black images", std::nullopt, [=](Observation& o) { o.stereo->left.setTo(0); o.stereo->right.setTo(0); }},
      {"NaN pressures", pr, [=](Observation& o) { o.pressure->p_rel_pa.setConstant(nan); }},
      {"infinite pressures", pr, [=](Observation& o) { o.pressure->p_rel_pa(3, 10) = inf; }},
      {"eight ports for nine", pr, [=](Observation& o) { o.pressure->p_rel_pa = Eigen::MatrixXd::Zero(8, 64); }},
      {"ten ports for nine", pr, [=](Observation& o) { o.pressure->p_rel_pa = Eigen::MatrixXd::Zero(10, 64); }},
      {"an empty window", pr, [=](Observation& o) { o.pressure->p_rel_pa.resize(9, 0); }},
      {"a zero period", pr, [=](Observation& o) { o.pressure->period_s = 0.0; }},
      {"a NaN period", pr, [=](Observation& o) { o.pressure->period_s = nan; }},
      {"a huge wake", std::nullopt, [=](Observation& o) { o.pressure->p_rel_pa.setConstant(1e9); }},
  };
}

TEST_P(EstimatorContract, BrokenInputsNeverThrowAndNeverLie) {
  auto e = make();
  const Modalities required = e->required();
  for (const auto& m : mutations()) {
    Observation obs = plausible();
    m.mutate(obs);
    e->reset();
    Estimate est;
    EXPECT_NO_THROW(est = e->estimate(obs)) << m.what;
    expect_honest(est, m.what);
    if (m.broken && required.contains(*m.broken)) {
      EXPECT_FALSE(est.valid) << GetParam() << " on " << m.what;
      EXPECT_EQ(est.reason, InvalidReason::kBadInput) << GetParam() << " on " << m.what << ": " << to_string(est.reason)
                                                      << " (" << est.invalid_reason << ")";
    }
  }
}

TEST_P(EstimatorContract, NonFiniteTimesAreBadInput) {
  auto e = make();
  for (double t : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Observation obs = plausible();
    obs.t_s = t;
    const Estimate est = e->estimate(obs);
    EXPECT_FALSE(est.valid) << t;
    EXPECT_EQ(est.reason, InvalidReason::kBadInput) << t << ": " << est.invalid_reason;
  }
}

// Stateless estimators do not care about the order of times; the Kalman fusion refuses a time
// before the last one, coded kBadInput, and restarts (estimator.hpp).
TEST_P(EstimatorContract, TimesThatGoBackwardsFollowTheContract) {
  auto e = make();
  Observation later = plausible(), earlier = plausible();
  later.t_s = 70.0;
  earlier.t_s = 69.0;
  (void)e->estimate(later);
  const Estimate back = e->estimate(earlier);
  expect_honest(back, "a time that went backwards");
  if (GetParam() == "kalman") {
    EXPECT_FALSE(back.valid);
    EXPECT_EQ(back.reason, InvalidReason::kBadInput) << back.invalid_reason;
    EXPECT_NE(back.invalid_reason.find("backwards"), std::string::npos) << back.invalid_reason;
    // It restarted: the same observation now agrees with a fresh instance's first answer.
    const Estimate again = e->estimate(earlier);
    const Estimate fresh = make()->estimate(earlier);
    EXPECT_EQ(again.valid, fresh.valid);
    EXPECT_EQ(again.reason, fresh.reason) << again.invalid_reason << " / " << fresh.invalid_reason;
  } else {
    const Estimate fresh = make()->estimate(earlier);
    EXPECT_EQ(back.valid, fresh.valid) << back.invalid_reason;
    EXPECT_EQ(back.reason, fresh.reason) << back.invalid_reason << " / " << fresh.invalid_reason;
    if (back.valid && fresh.valid) EXPECT_TRUE(back.position_world_m.isApprox(fresh.position_world_m, 1e-12));
  }
}

TEST_P(EstimatorContract, FittedOnRealDataEveryValidEstimateIsHonestAndCloneAgrees) {
  const data::DatasetReader reader(testing::small_dataset_dir());
  rig_ = reader.header().rig;
  auto e = make();
  std::vector<std::string> ids = reader.case_ids();
  std::vector<std::vector<std::size_t>> train(ids.size(), {0, 1, 2});
  e->fit(data::DatasetSource(reader, ids, train));
  auto copy = e->clone();
  std::size_t valid = 0;
  for (const auto& id : ids) {
    const auto c = reader.open_case(id);
    const Observation obs = c.observation(3);
    const Estimate a = e->estimate(obs);
    expect_honest(a, id);
    if (a.valid) EXPECT_TRUE(obs.available().contains_all(a.modalities)) << id << ": " << a.modalities.to_string();
    valid += a.valid ? 1 : 0;
    if (copy) {
      const Estimate b = copy->estimate(obs);
      EXPECT_EQ(a.valid, b.valid) << id;
      if (a.valid && b.valid) EXPECT_TRUE(a.position_world_m.isApprox(b.position_world_m, 1e-12)) << id;
    }
  }
  RecordProperty("valid", static_cast<int>(valid));
}

INSTANTIATE_TEST_SUITE_P(AllRegistered, EstimatorContract, ::testing::ValuesIn(registered_types()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(EstimatorContract);

TEST(EstimatorContractCoverage, EveryBuiltLayerRegistersItsEstimators) {
  const auto types = registered_types();
#if TRIFUSE_HAS_GEOMETRY
  for (const char* t : {"acoustic_trilateration", "stereo_triangulation", "wake_fit"})
    EXPECT_NE(std::find(types.begin(), types.end(), t), types.end()) << t << " is not registered";
#else
  GTEST_SKIP() << "built without the geometry layer";
#endif
}

}  // namespace
}  // namespace trifuse::eval
