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

TEST(Prediction, TheEstimatesTableShowsTheErrorOrTheReason) {
  Prediction valid;
  valid.case_id = "x080_y070_R";
  valid.frame = 3;
  valid.truth.x_m = 0.8;
  valid.truth.y_m = 0.7;
  valid.truth.direction = Direction::kRight;
  valid.estimate.valid = true;
  valid.estimate.position_world_m = {0.83, 0.74};  // 0.05 m off
  valid.estimate.covariance_m2 = Eigen::Matrix2d::Identity() * 0.0004;
  valid.estimate.modalities = Modality::kAcoustic;
  Prediction invalid = valid;
  invalid.estimate = Estimate::invalid("no wake above the still-water noise");
  const std::string t = estimates_table({valid, invalid});
  ASSERT_EQ(std::count(t.begin(), t.end(), '\n'), 3) << t;
  const std::string row1 = t.substr(t.find('\n') + 1, t.find('\n', t.find('\n') + 1) - t.find('\n') - 1);
  EXPECT_NE(row1.find("x080_y070_R"), std::string::npos) << row1;
  EXPECT_NE(row1.find(" R | "), std::string::npos) << row1;
  EXPECT_NE(row1.find("0.050"), std::string::npos) << "the error" << row1;
  EXPECT_NE(row1.find("0.020"), std::string::npos) << "the SD" << row1;
  EXPECT_NE(row1.find(Modalities(Modality::kAcoustic).to_string()), std::string::npos) << row1;
  EXPECT_NE(t.find("not_detected: no wake above the still-water noise"), std::string::npos) << t;
}

}  // namespace
}  // namespace trifuse::eval
