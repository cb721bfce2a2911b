// predictions.csv rows: the columns of docs/benchmark.md, and an invalid row's reason led by its
// code, so a script splits the invalid rows by cause without parsing words.
#include <gtest/gtest.h>

#include <algorithm>

#include "trifuse/eval/prediction.hpp"

namespace trifuse::eval {
namespace {

std::string last_field(const std::string& row) { return row.substr(row.rfind(',') + 1); }

TEST(Prediction, AnInvalidRowLeadsItsReasonWithTheCode) {
  Prediction p;
  p.estimator = "acoustic_trilateration";
  p.estimate = Estimate::invalid("ranger 2 reads NaN", InvalidReason::kBadInput);
  const std::string row = prediction_csv_row(p);
  EXPECT_EQ(last_field(row), "bad_input: ranger 2 reads NaN");
  const std::string header = kPredictionsHeader;
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), std::count(header.begin(), header.end(), ','));
  p.estimate = Estimate::invalid("no cluster");
  EXPECT_EQ(last_field(prediction_csv_row(p)), "not_detected: no cluster");
}

TEST(Prediction, AValidRowHasNoReason) {
  Prediction p;
  p.estimate.valid = true;
  p.estimate.position_world_m = {1.0, 0.7};
  p.estimate.covariance_m2 = Eigen::Matrix2d::Identity() * 1e-4;
  EXPECT_EQ(last_field(prediction_csv_row(p)), "");
}

}  // namespace
}  // namespace trifuse::eval
