// Metrics: one result row of metrics.json (schema trifuse.metrics/1, docs/benchmark.md) per
// estimator x protocol x condition, computed from that slice's predictions.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "trifuse/eval/prediction.hpp"

namespace trifuse::eval {

/// RMSE and SD of an error series (NaN when empty).
struct ErrorStats {
  double rmse = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();
};

/// Mean and extrema of the estimated d over the valid estimates of one true action.
struct DirectionSpread {
  std::size_t n = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
};

/// One row of metrics.json. Every key is always written; null where it cannot apply.
struct ResultRow {
  std::string estimator, protocol, condition;
  std::size_t n = 0;        ///< test observations in the condition
  std::size_t n_valid = 0;
  double valid_fraction = std::numeric_limits<double>::quiet_NaN();
  ErrorStats px, py, d;     ///< the paper's normalized units
  double position_rmse_m = std::numeric_limits<double>::quiet_NaN();
  double direction_accuracy = std::numeric_limits<double>::quiet_NaN();
  std::array<std::array<std::size_t, 3>, 3> confusion_counts{};  ///< [true][predicted], L S R
  std::array<double, 3> precision{}, recall{};                  ///< NaN where undefined
  std::array<DirectionSpread, 3> d_by_action;                   ///< L, S, R
  double coverage95 = std::numeric_limits<double>::quiet_NaN();
  double latency_median_ms = std::numeric_limits<double>::quiet_NaN();
  double latency_p95_ms = std::numeric_limits<double>::quiet_NaN();
  std::optional<double> crlb_m;          ///< range-only estimators only
  std::optional<double> rmse_over_crlb;
  std::size_t internal_errors = 0;       ///< invalid estimates with InvalidReason::kInternalError
};

/// Computes the row for the predictions `rows` (already filtered to one estimator, protocol
/// and condition). `range_only` asks for the Cramer-Rao columns, over the valid estimates
/// whose bound is defined.
ResultRow compute_result(const std::string& estimator, const std::string& protocol, const std::string& condition,
                         const std::vector<const Prediction*>& rows, bool range_only);

/// Squared Mahalanobis distance of the truth from a valid estimate; NaN when its covariance is
/// not finite symmetric positive-definite.
double mahalanobis2(const Estimate& e, const GroundTruth& truth);

/// metrics.json text (schema trifuse.metrics/1) for the experiment `name`.
std::string metrics_json(const std::string& name, const std::vector<ResultRow>& rows);

}  // namespace trifuse::eval
