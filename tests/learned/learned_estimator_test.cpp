// LearnedEstimator: fit() trains and calibrates, estimates are honest, broken input is an invalid
// estimate with a reason, and a fit cache makes a second fit load instead of train.
#include "trifuse/learned/learned_estimator.hpp"

#include <filesystem>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "learned_fixtures.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/core/thread_budget.hpp"

namespace trifuse::learned {
namespace {

namespace fs = std::filesystem;

class KeyedSource : public testing::VectorSource {
 public:
  std::string content_key() const override { return "synthetic 3x8"; }
};

LearnedEstimatorOptions tiny_options() {
  LearnedEstimatorOptions o;
  o.model_set = {"input.size_px=32", "acoustic_features=heatmap_and_ranges"};
  o.train.epochs = 2;
  o.train.batch_size = 8;
  o.train.optimizer = OptimizerKind::kAdamW;
  o.train.learning_rate = 1e-3;
  o.train.threads = 1;
  o.train.validation_every = 4;
  o.preprocess_workers = 1;
  return o;
}

TEST(LearnedEstimator, FitTrainsAndEveryEstimateIsHonest) {
  LearnedEstimator e("net", tiny_options(), SensorRig::paper_default(), "");
  EXPECT_FALSE(e.trained());
  EXPECT_FALSE(e.estimate(testing::observation(0, 0)).valid);
  const testing::VectorSource src = testing::source(3, 8);
  e.fit(src);
  ASSERT_TRUE(e.trained());
  EXPECT_EQ(e.required(), Modalities::all());
  for (int c = 0; c < 3; ++c) {
    const Estimate est = e.estimate(testing::observation(1, c));
    ASSERT_TRUE(est.valid) << est.invalid_reason;
    EXPECT_TRUE(est.covariance_m2.allFinite());
    EXPECT_GT(est.covariance_m2.determinant(), 0.0);
    EXPECT_NEAR(est.direction_prob[0] + est.direction_prob[1] + est.direction_prob[2], 1.0, 1e-9);
  }
  const auto copy = e.clone();
  const Observation o = testing::observation(2, 1);
  EXPECT_TRUE(copy->estimate(o).position_world_m.isApprox(e.estimate(o).position_world_m, 0.0));
}

// Each estimate runs LibTorch on its thread's budget (a bench test worker's latency_threads),
// and an explicit inference_threads wins over the budget.
TEST(LearnedEstimator, AnEstimateRunsOnItsThreadsBudget) {
  LearnedEstimatorOptions o = tiny_options();
  LearnedEstimator budgeted("net", o, SensorRig::paper_default(), "");
  budgeted.fit(testing::source(3, 8));
  o.inference_threads = 2;
  LearnedEstimator explicit_two("net", o, SensorRig::paper_default(), "");
  explicit_two.fit(testing::source(3, 8));
  const auto threads_after_estimate = [](Estimator& e) {
    int n = 0;
    std::thread([&] {
      const ThreadBudgetScope budget(1, "");
      EXPECT_TRUE(e.estimate(testing::observation(1, 0)).valid);
      n = torch::get_num_threads();
    }).join();
    return n;
  };
  EXPECT_EQ(threads_after_estimate(budgeted), 1);
  EXPECT_EQ(threads_after_estimate(explicit_two), 2);
}

TEST(LearnedEstimator, AWindowOfAnotherShapeIsAnInvalidEstimateNamingBoth) {
  LearnedEstimator e("net", tiny_options(), SensorRig::paper_default(), "");
  e.fit(testing::source(3, 8));
  Observation o = testing::observation(0, 0);
  o.pressure->p_rel_pa = Eigen::MatrixXd::Random(9, 20) * 10.0;
  const Estimate est = e.estimate(o);
  EXPECT_FALSE(est.valid);
  EXPECT_NE(est.invalid_reason.find("64"), std::string::npos) << est.invalid_reason;
  EXPECT_EQ(est.invalid_reason.rfind("estimator failed", 0), std::string::npos) << est.invalid_reason;
  EXPECT_EQ(e.pressure_window(), (PressureWindowShape{64, 0.5}));
}

TEST(LearnedEstimator, ASecondFitOnTheSameDataLoadsTheCachedCheckpoint) {
  const fs::path dir = fs::temp_directory_path() / ("trifuse_fitcache_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  LearnedEstimatorOptions o = tiny_options();
  o.fit_cache_dir = dir.string();
  KeyedSource src;
  src.items = testing::source(3, 8).items;
  LearnedEstimator a("a", o, SensorRig::paper_default(), "");
  a.fit(src);
  const int passes_after_first = src.passes;
  LearnedEstimator b("b", o, SensorRig::paper_default(), "");
  b.fit(src);
  EXPECT_EQ(src.passes, passes_after_first) << "the second fit read the data again instead of loading";
  const Observation obs = testing::observation(3, 2);
  EXPECT_TRUE(a.estimate(obs).position_world_m.isApprox(b.estimate(obs).position_world_m, 1e-12));
  EXPECT_EQ(a.history_json(), b.history_json());
  o.train.epochs = 3;  // another recipe: another key, a new training (on the cached samples)
  LearnedEstimator c("c", o, SensorRig::paper_default(), "");
  c.fit(src);
  EXPECT_EQ(nlohmann::json::parse(c.history_json()).size(), 3u);
  EXPECT_EQ(nlohmann::json::parse(b.history_json()).size(), 2u);
  EXPECT_EQ(src.passes, passes_after_first) << "the preprocessed samples are cached too";
  fs::remove_all(dir);
}

TEST(LearnedEstimator, BadOptionsAreListedTogether) {
  YAML::Node n = YAML::Load("{train: {epochs: 0, batch_size: 0}, covariance_floor_m: -1, inference_threads: -1}");
  try {
    config::load<LearnedEstimatorOptions>(n, "exp.yaml", "estimators[0]");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    for (const char* key : {"train.epochs", "train.batch_size", "covariance_floor_m", "inference_threads"})
      EXPECT_NE(m.find(key), std::string::npos) << key << " missing in: " << m;
  }
}

}  // namespace
}  // namespace trifuse::learned

namespace trifuse::learned {
namespace {

TEST(LearnedEstimator, ABrokenSensorIsAnInvalidEstimateNamingIt) {
  LearnedEstimator e("net", tiny_options(), SensorRig::paper_default(), "");
  e.fit(testing::source(3, 8));
  Observation black = testing::observation(4, 0);
  black.stereo->left.setTo(cv::Scalar::all(0));
  EXPECT_NE(e.estimate(black).invalid_reason.find("black"), std::string::npos);

  e.reset();
  const Observation o = testing::observation(5, 1);
  const Estimate first = e.estimate(o);
  EXPECT_TRUE(first.valid) << first.invalid_reason;
  const Estimate again = e.estimate(o);
  EXPECT_FALSE(again.valid);
  EXPECT_NE(again.invalid_reason.find("frozen"), std::string::npos) << again.invalid_reason;
  e.reset();
  EXPECT_TRUE(e.estimate(o).valid) << "after a reset the previous frame is forgotten";

  Observation stuck = testing::observation(6, 2);
  stuck.pressure->p_rel_pa.row(4).tail(12).setConstant(17.0);
  const Estimate s = e.estimate(stuck);
  EXPECT_FALSE(s.valid);
  EXPECT_NE(s.invalid_reason.find("port 4"), std::string::npos) << s.invalid_reason;

  Observation dead_ranger = testing::observation(7, 2);
  dead_ranger.ranges->range_m[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(e.estimate(dead_ranger).valid) << "a dead ranger leaves the heatmap to the other beams";
}

// fitted_config: the trained network and its architecture beside the config, loadable from there
// and the same; a second network of the same name saved into the directory keeps the first's files.
TEST(LearnedEstimator, FittedConfigSavesItsWeightsBesideTheConfigAndTwoOfOneNameBothKeepTheirs) {
  const fs::path dir = fs::temp_directory_path() / ("trifuse_saved_net_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  LearnedEstimator e("net/one", tiny_options(), SensorRig::paper_default(), "");
  e.fit(testing::source(3, 8));
  const YAML::Node first = e.fitted_config(dir.string());
  const YAML::Node second = e.fitted_config(dir.string());
  EXPECT_EQ(first["checkpoint"].as<std::string>(), "net_one.pt");
  EXPECT_EQ(first["model"].as<std::string>(), "net_one.model.yaml");
  EXPECT_EQ(second["checkpoint"].as<std::string>(), "net_one_2.pt");
  EXPECT_TRUE(fs::exists(dir / "net_one.pt") && fs::exists(dir / "net_one_2.pt"));
  YAML::Node options = YAML::Clone(second);
  options.remove("type");
  options.remove("name");
  const auto o = config::load<LearnedEstimatorOptions>(options, (dir / "estimator.yaml").string());
  LearnedEstimator loaded("net/one", o, SensorRig::paper_default(), (dir / "estimator.yaml").string());
  ASSERT_TRUE(loaded.trained());
  const Observation obs = testing::observation(3, 2);
  EXPECT_EQ(loaded.estimate(obs).position_world_m, e.estimate(obs).position_world_m);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trifuse::learned
