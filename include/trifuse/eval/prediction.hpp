// Prediction: one estimator's answer on one test observation, with the truth and eval's
// visibility beside it: a row of predictions.csv and the input of every metric.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "trifuse/core/estimate.hpp"
#include "trifuse/core/ground_truth.hpp"
#include "trifuse/eval/condition.hpp"

namespace trifuse::eval {

struct Prediction {
  std::string estimator;
  std::string protocol;
  std::string case_id;
  std::size_t frame = 0;
  double t_s = 0.0;
  GroundTruth truth;
  Estimate estimate;
  int beams_seeing = 0;
  double in_view = 0.0;
  double wake_ratio = 0.0;            ///< NaN without a pressure window
  std::optional<double> crlb_m;       ///< range-only bound of this observation, when defined

  ConditionInput condition_input() const {
    return {truth.x_m, truth.y_m, beams_seeing, in_view, wake_ratio, truth.direction};
  }
};

/// The exact header of predictions.csv (docs/benchmark.md).
extern const char* const kPredictionsHeader;
/// One CSV line (no newline) for `p`. An invalid row's invalid_reason is "<code>: <words>", the code
/// being to_string(InvalidReason) (bad_input, not_detected, ...).
std::string prediction_csv_row(const Prediction& p);
/// The whole file: header and rows.
std::string predictions_csv(const std::vector<Prediction>& rows);

/// The estimates as a fixed-width table for people (trifuse estimate): one line per row with
/// the truth, the estimate and its error, SDs and direction probabilities, its latency, and the
/// modalities it came from, or the reason it is invalid.
std::string estimates_table(const std::vector<Prediction>& rows);

}  // namespace trifuse::eval
