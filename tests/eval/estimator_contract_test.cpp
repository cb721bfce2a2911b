// The Estimator contract, checked once for every registered estimator type (built with its
// default options on the paper rig): broken or missing inputs give an invalid estimate with a
// reason, never an exception or a crash; a valid estimate carries a finite, symmetric
// positive-definite covariance that the estimator set, and direction probabilities that sum
// to one. Internal errors (an exception the base class caught) count as failures.
#include <gtest/gtest.h>

#include <set>

#include <opencv2/core.hpp>

#include "eval_fixtures.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/data/dataset_source.hpp"

namespace trifuse::eval {
namespace {

std::vector<std::string> registered_types() {
  std::vector<std::string> out;
  for (const auto& t : builtin_registry().types())
    if (t.rfind("test_", 0) != 0) out.push_back(t);
  return out;
}

// The strategies need members: they get every single estimator type of the build.
const std::set<std::string> kStrategies = {"gated", "covariance_weighted", "kalman"};

// `{type: T}`, with the options that keep a learned network's training to seconds here.
YAML::Node estimator_node(const std::string& type) {
  YAML::Node node;
  node["type"] = type;
  if (type == "learned_net") {
    node["model_set"].push_back("input.size_px=32");
    node["train"]["epochs"] = 1;
    node["train"]["batch_size"] = 8;
    node["train"]["optimizer"] = "adamw";
    node["train"]["learning_rate"] = 1e-3;
    node["train"]["threads"] = 1;
    node["preprocess_workers"] = 1;
  }
  return node;
}

class EstimatorContract : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Estimator> make() const {
    YAML::Node node = estimator_node(GetParam());
    if (kStrategies.count(GetParam())) {
      YAML::Node members(YAML::NodeType::Sequence);
      for (const auto& t : registered_types())
        if (!kStrategies.count(t)) members.push_back(estimator_node(t));
      if (members.size() == 0) {
        YAML::Node m;
        m["type"] = "test_echo_centroid";
        testing::register_test_estimator();
        members.push_back(m);
      }
      if (GetParam() == "kalman") {
        YAML::Node inner;
        inner["type"] = "covariance_weighted";
        inner["members"] = members;
        node["member"] = inner;
      } else {
        node["members"] = members;
      }
    }
    return builtin_registry().create(node, rig_, "contract test");
  }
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
    EXPECT_NE(e.invalid_reason.rfind("estimator failed", 0), 0u) << GetParam() << " on " << what << ": " << e.invalid_reason;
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
    EXPECT_NE(est.invalid_reason.find("missing modality"), std::string::npos) << est.invalid_reason;
  }
}

TEST_P(EstimatorContract, BrokenInputsNeverThrowAndNeverLie) {
  auto e = make();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::pair<std::string, Observation>> cases;
  auto add = [&](const std::string& what, auto&& mutate) {
    Observation o = plausible();
    mutate(o);
    cases.emplace_back(what, o);
  };
  add("plausible input", [](Observation&) {});
  add("NaN ranges", [&](Observation& o) { o.ranges->range_m.setConstant(nan); });
  add("infinite ranges", [&](Observation& o) { o.ranges->range_m.setConstant(inf); });
  add("negative ranges", [&](Observation& o) { o.ranges->range_m.setConstant(-1.0); });
  add("three ranges for four rangers", [&](Observation& o) { o.ranges->range_m = Eigen::Vector3d(1, 1, 1); });
  add("no ranges at all", [&](Observation& o) { o.ranges->range_m.resize(0); });
  add("empty images", [&](Observation& o) { o.stereo = StereoImages{cv::Mat(), cv::Mat()}; });
  add("small images", [&](Observation& o) { o.stereo = StereoImages{cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(9)), cv::Mat(10, 10, CV_8UC3)}; });
  add("float images", [&](Observation& o) {
    o.stereo = StereoImages{cv::Mat(240, 320, CV_32FC3, cv::Scalar::all(0.5)), cv::Mat(240, 320, CV_32FC3, cv::Scalar::all(0.5))};
  });
  add("grey images", [&](Observation& o) { o.stereo = StereoImages{cv::Mat(240, 320, CV_8UC1), cv::Mat(240, 320, CV_8UC1)}; });
  add("left and right of different sizes", [&](Observation& o) { o.stereo->right = cv::Mat(120, 160, CV_8UC3); });
  add("black images", [&](Observation& o) { o.stereo->left.setTo(0); o.stereo->right.setTo(0); });
  add("NaN pressures", [&](Observation& o) { o.pressure->p_rel_pa.setConstant(nan); });
  add("infinite pressures", [&](Observation& o) { o.pressure->p_rel_pa(3, 10) = inf; });
  add("eight ports for nine", [&](Observation& o) { o.pressure->p_rel_pa = Eigen::MatrixXd::Zero(8, 64); });
  add("an empty window", [&](Observation& o) { o.pressure->p_rel_pa.resize(9, 0); });
  add("a zero period", [&](Observation& o) { o.pressure->period_s = 0.0; });
  add("a huge wake", [&](Observation& o) { o.pressure->p_rel_pa.setConstant(1e9); });
  for (const auto& [what, obs] : cases) {
    Estimate est;
    EXPECT_NO_THROW(est = e->estimate(obs)) << what;
    expect_honest(est, what);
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
