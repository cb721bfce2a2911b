// Metrics: one result row from hand-made predictions, and the metrics.json contract.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "trifuse/eval/metrics.hpp"

namespace trifuse::eval {
namespace {

Prediction make(double tx, double ty, Direction td, bool valid, double ex, double ey, double d, double var = 0.01) {
  Prediction p;
  p.truth.x_m = tx;
  p.truth.y_m = ty;
  p.truth.direction = td;
  if (valid) {
    p.estimate.valid = true;
    p.estimate.position_world_m = {ex, ey};
    p.estimate.covariance_m2 = Eigen::Matrix2d::Identity() * var;
    p.estimate.d = d;
  } else {
    p.estimate = Estimate::invalid("no echo");
  }
  p.estimate.timings.total_ms = 1.0;
  return p;
}

TEST(Metrics, ErrorsValidityAndCoverageByHand) {
  std::vector<Prediction> ps = {
      make(1.0, 1.0, Direction::kLeft, true, 1.1, 1.0, 0.0),     // 0.1 m off: inside 0.1 m sd
      make(1.0, 1.0, Direction::kStraight, true, 1.0, 1.3, 0.5),  // 0.3 m off: 3 sd, outside
      make(1.0, 1.0, Direction::kRight, true, 1.0, 1.0, 0.6),     // classified S
      make(1.0, 1.0, Direction::kRight, false, 0, 0, 0),
  };
  ps[3].estimate.timings.total_ms = 3.0;
  std::vector<const Prediction*> rows;
  for (const auto& p : ps) rows.push_back(&p);
  const ResultRow r = compute_result("e", "paper", "all", rows, false);
  EXPECT_EQ(r.n, 4u);
  EXPECT_EQ(r.n_valid, 3u);
  EXPECT_DOUBLE_EQ(r.valid_fraction, 0.75);
  EXPECT_NEAR(r.position_rmse_m, std::sqrt((0.01 + 0.09) / 3.0), 1e-12);
  EXPECT_NEAR(r.px.rmse, std::sqrt(0.05 * 0.05 / 3.0), 1e-12);
  EXPECT_NEAR(r.py.rmse, std::sqrt(0.075 * 0.075 / 3.0), 1e-12);
  EXPECT_NEAR(r.d.rmse, std::sqrt(0.4 * 0.4 / 3.0), 1e-12);
  EXPECT_NEAR(r.coverage95, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.direction_accuracy, 2.0 / 3.0, 1e-12);
  EXPECT_EQ(r.confusion_counts[2][1], 1u);
  EXPECT_DOUBLE_EQ(r.recall[2], 0.0);
  EXPECT_DOUBLE_EQ(r.precision[1], 0.5);
  EXPECT_DOUBLE_EQ(r.d_by_action[2].mean, 0.6);
  EXPECT_DOUBLE_EQ(r.latency_median_ms, 1.0);
  EXPECT_NEAR(r.latency_p95_ms, 2.7, 1e-12);
  EXPECT_FALSE(r.crlb_m.has_value());
}

TEST(Metrics, InternalErrorsAreCountedFromTheReasonCode) {
  auto bug = make(1.0, 1.0, Direction::kLeft, false, 0, 0, 0);
  bug.estimate = Estimate::invalid("estimator failed: vector::at", InvalidReason::kInternalError);
  auto dead = make(1.0, 1.0, Direction::kLeft, false, 0, 0, 0);
  // A reason that reads like a failure but carries a sensor's code is not an internal error.
  dead.estimate = Estimate::invalid("estimator failed to hear an echo", InvalidReason::kBadInput);
  auto unseen = make(1.0, 1.0, Direction::kLeft, false, 0, 0, 0);
  const std::vector<const Prediction*> rows = {&bug, &dead, &unseen, &bug};
  const ResultRow r = compute_result("e", "paper", "all", rows, false);
  EXPECT_EQ(r.internal_errors, 2u);
  EXPECT_EQ(r.n_valid, 0u);
}

TEST(Metrics, CrlbRatioComparesLikeWithLike) {
  auto a = make(1.0, 2.0, Direction::kStraight, true, 1.03, 2.0, 0.5);
  a.crlb_m = 0.02;
  auto b = make(1.0, 2.0, Direction::kStraight, true, 1.5, 2.0, 0.5);  // no bound: left out of the ratio
  const ResultRow r = compute_result("e", "p", "all", {&a, &b}, true);
  ASSERT_TRUE(r.crlb_m.has_value());
  EXPECT_DOUBLE_EQ(*r.crlb_m, 0.02);
  EXPECT_NEAR(*r.rmse_over_crlb, 1.5, 1e-12);
}

TEST(Metrics, CovarianceThatIsNotPositiveDefiniteNeverCovers) {
  auto p = make(1.0, 1.0, Direction::kStraight, true, 1.0, 1.0, 0.5);
  p.estimate.covariance_m2 << 1, 2, 2, 1;
  EXPECT_TRUE(std::isnan(mahalanobis2(p.estimate, p.truth)));
  p.estimate.covariance_m2 = Eigen::Matrix2d::Constant(std::nan(""));
  EXPECT_TRUE(std::isnan(mahalanobis2(p.estimate, p.truth)));
  EXPECT_DOUBLE_EQ(compute_result("e", "p", "all", {&p}, false).coverage95, 0.0);
}

TEST(Metrics, JsonCarriesEveryKeyOfTheSchemaEvenWhenEmpty) {
  const ResultRow empty = compute_result("e", "p", "far", {}, true);
  const auto j = nlohmann::json::parse(metrics_json("x", {empty}));
  EXPECT_EQ(j["schema"], "trifuse.metrics/1");
  EXPECT_EQ(j["experiment"], "x");
  const auto& r = j["results"][0];
  for (const char* k : {"estimator", "protocol", "condition", "n", "valid_fraction", "px", "py", "d", "position_rmse_m",
                        "direction", "coverage95", "latency_ms", "crlb_m", "rmse_over_crlb", "internal_errors"})
    EXPECT_TRUE(r.contains(k)) << k;
  for (const char* k : {"accuracy", "confusion", "precision", "recall"}) EXPECT_TRUE(r["direction"].contains(k)) << k;
  EXPECT_TRUE(r["px"].contains("rmse") && r["px"].contains("sd"));
  EXPECT_TRUE(r["latency_ms"].contains("median") && r["latency_ms"].contains("p95"));
  EXPECT_TRUE(r["position_rmse_m"].is_null());
  EXPECT_EQ(r["n"], 0);
}

}  // namespace
}  // namespace trifuse::eval
