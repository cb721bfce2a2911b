// trifuse fit (run_fit): fits one estimator of an experiment, saves it, checks the saved one, and
// the saved estimator in an experiment ({file: ...}) as bench runs it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "eval_fixtures.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/eval/bench.hpp"
#include "trifuse/eval/experiment_config.hpp"
#include "trifuse/eval/fit_run.hpp"
#include "trifuse/eval/train_run.hpp"

namespace trifuse::eval {
namespace {

namespace fs = std::filesystem;

ExperimentConfig experiment(const testing::TempDir& tmp, const std::string& estimators) {
  testing::register_test_estimator();
  const std::string yaml = "name: fit\nseed: 3\nthreads: 2\ndatasets:\n  small:\n    dir: " + testing::small_dataset_dir() +
                           "\nprotocols:\n  - type: paper\n  - type: unseen_locations\nestimators:\n" + estimators;
  testing::write_text(tmp.sub("exp.yaml"), yaml);
  return ExperimentConfig::load(tmp.sub("exp.yaml"));
}

TEST(FitRun, SavesAnEstimatorThatBenchRunsAsTheFittedOne) {
  TRIFUSE_SKIP_WITHOUT_GEOMETRY();
  const testing::TempDir tmp;
  const ExperimentConfig cfg = experiment(tmp, "  - {type: acoustic_trilateration, name: rangers}\n");
  FitRequest req;
  req.out_dir = tmp.sub("fitted");
  req.verify = 12;
  const FitRunResult r = run_fit(cfg, req, {});
  EXPECT_EQ(r.estimator, "rangers");
  EXPECT_EQ(r.protocol, "paper training split");
  EXPECT_EQ(r.train_observations, 54u);
  EXPECT_EQ(r.verified, 12u);
  ASSERT_TRUE(fs::exists(tmp.sub("fitted/estimator.yaml")));
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(tmp.str())) entries += e.path().filename() == "fitted" ? 0 : 1;
  EXPECT_EQ(entries, 1u) << "only exp.yaml beside it: no staging directory is left";

  // The same experiment with the saved estimator in its place (relative to the experiment file)
  // gives the fitted one's paper predictions exactly.
  const BenchResult fitted = run_bench(cfg);
  const ExperimentConfig saved = experiment(tmp, "  - {file: fitted/estimator.yaml}\n");
  EXPECT_EQ(estimator_name(saved.estimators[0]), "rangers");
  EXPECT_TRUE(fs::path(saved.estimators[0]["file"].Scalar()).is_absolute());
  const BenchResult loaded = run_bench(saved);
  ASSERT_EQ(loaded.predictions.size(), fitted.predictions.size());
  std::size_t paper = 0;
  for (std::size_t i = 0; i < fitted.predictions.size(); ++i) {
    const Prediction& a = fitted.predictions[i];
    const Prediction& b = loaded.predictions[i];
    ASSERT_EQ(a.protocol, b.protocol);
    if (a.protocol != "paper") continue;
    ++paper;
    EXPECT_EQ(estimate_difference(a.estimate, b.estimate), "") << a.case_id << " frame " << a.frame;
  }
  EXPECT_EQ(paper, 18u);
}

TEST(FitRun, ADeploymentFitTakesEveryFrameAndIsCheckedOnThem) {
  TRIFUSE_SKIP_WITHOUT_GEOMETRY();
  const testing::TempDir tmp;
  FitRequest req;
  req.out_dir = tmp.sub("fitted");
  req.all_frames = true;
  req.verify = 1000;
  const FitRunResult r = run_fit(experiment(tmp, "  - {type: acoustic_trilateration}\n"), req, {});
  EXPECT_EQ(r.protocol, "every frame");
  EXPECT_EQ(r.train_observations, 72u);  // 18 cases x 4 frames
  EXPECT_EQ(r.verified, 72u);
}

TEST(FitRun, AnEstimatorThatCannotBeSavedIsAConfigErrorAndTheOutputIsKept) {
  const testing::TempDir tmp;
  const ExperimentConfig cfg = experiment(tmp, "  - {type: test_echo_centroid, name: centroid}\n");
  testing::write_text(tmp.sub("fitted/keep.txt"), "an earlier run's output\n");
  FitRequest req;
  req.out_dir = tmp.sub("fitted");
  try {
    run_fit(cfg, req, {});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("centroid): this estimator type cannot be saved"), std::string::npos) << e.what();
  }
  EXPECT_EQ(testing::read_text(tmp.sub("fitted/keep.txt")), "an earlier run's output\n");
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(tmp.str())) entries += e.path().filename() == "fitted" ? 0 : 1;
  EXPECT_EQ(entries, 1u) << "only exp.yaml: no staging directory is left";
}

TEST(FitRun, TwoSavedEstimatorsOfOneNameAreAConfigError) {
  TRIFUSE_SKIP_WITHOUT_GEOMETRY();
  const testing::TempDir tmp;
  FitRequest req;
  req.out_dir = tmp.sub("fitted");
  req.verify = 0;
  run_fit(experiment(tmp, "  - {type: wake_fit}\n"), req, {});
  EXPECT_THROW(experiment(tmp, "  - {file: fitted/estimator.yaml}\n  - {file: fitted/estimator.yaml}\n"), ConfigError);
  const ExperimentConfig two = experiment(tmp, "  - {file: fitted/estimator.yaml}\n  - {file: fitted/estimator.yaml, name: again}\n");
  EXPECT_EQ(estimator_name(two.estimators[1]), "again");
}

TEST(FitRun, ASavedNetworkIsTrainedAlreadyAndTrifuseTrainSaysSo) {
  if (!builtin_registry().contains("learned_net")) GTEST_SKIP() << "built without the learned layer";
  const testing::TempDir tmp;
  const std::string net = "  - {type: learned_net, name: net, model_set: [input.size_px=32], preprocess_workers: 1,\n"
                          "     train: {epochs: 1, batch_size: 8, optimizer: adamw, learning_rate: 0.001, threads: 1}}\n";
  FitRequest req;
  req.out_dir = tmp.sub("fitted");
  req.verify = 4;
  EXPECT_EQ(run_fit(experiment(tmp, net), req, {}).verified, 4u);
  EXPECT_TRUE(fs::exists(tmp.sub("fitted/net.pt")));
  const ExperimentConfig saved = experiment(tmp, "  - {file: fitted/estimator.yaml}\n");
  TrainRequest train;
  train.estimator = "net";
  train.out_dir = tmp.sub("train");
  try {
    run_training(saved, train, {});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("(net) is a saved network"), std::string::npos) << e.what();
  }
}

TEST(EstimateDifference, NamesTheFirstDifferenceAndTakesNaNAsEqual) {
  Estimate a;
  Estimate b;
  EXPECT_EQ(estimate_difference(a, b), "");  // both invalid, NaN positions
  a.valid = b.valid = true;
  a.reason = b.reason = InvalidReason::kNone;
  a.position_world_m = b.position_world_m = Eigen::Vector2d(1.0, 2.0);
  a.covariance_m2 = b.covariance_m2 = Eigen::Matrix2d::Identity();
  EXPECT_EQ(estimate_difference(a, b), "");
  b.position_world_m.y() = std::nextafter(2.0, 3.0);
  EXPECT_NE(estimate_difference(a, b).find("position"), std::string::npos);
  b.position_world_m.y() = 2.0;
  b.covariance_m2(0, 1) = 1e-300;
  EXPECT_NE(estimate_difference(a, b).find("covariance"), std::string::npos);
  b.covariance_m2(0, 1) = 0.0;
  b.direction_prob = {0.2, 0.3, 0.5};
  EXPECT_NE(estimate_difference(a, b).find("direction"), std::string::npos);
  b.direction_prob = a.direction_prob;
  b.d = 0.75;
  EXPECT_NE(estimate_difference(a, b).find("d differs"), std::string::npos);
  b.d = a.d;
  b.heading_rad = 0.1;
  EXPECT_NE(estimate_difference(a, b).find("heading"), std::string::npos);
  b.valid = false;
  EXPECT_NE(estimate_difference(a, b).find("valid"), std::string::npos);
}

}  // namespace
}  // namespace trifuse::eval
