#include "trifuse/eval/metrics.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "trifuse/core/coverage.hpp"

namespace trifuse::eval {

namespace {

ErrorStats stats(const std::vector<double>& e) {
  ErrorStats s;
  if (e.empty()) return s;
  double sum = 0, sum2 = 0;
  for (double v : e) {
    sum += v;
    sum2 += v * v;
  }
  const double n = static_cast<double>(e.size());
  s.rmse = std::sqrt(sum2 / n);
  const double mean = sum / n;
  s.sd = e.size() > 1 ? std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1))) : 0.0;
  return s;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void direction_metrics(ResultRow& r, const std::vector<const Prediction*>& valid) {
  std::size_t correct = 0;
  std::array<std::vector<double>, 3> ds;
  for (const Prediction* p : valid) {
    const auto t = static_cast<std::size_t>(p->truth.direction);
    const auto c = static_cast<std::size_t>(classify_direction(p->estimate.d));
    ++r.confusion_counts[t][c];
    if (t == c) ++correct;
    ds[t].push_back(p->estimate.d);
  }
  if (!valid.empty()) r.direction_accuracy = static_cast<double>(correct) / static_cast<double>(valid.size());
  for (std::size_t k = 0; k < 3; ++k) {
    std::size_t col = 0, row = 0;
    for (std::size_t j = 0; j < 3; ++j) {
      col += r.confusion_counts[j][k];
      row += r.confusion_counts[k][j];
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r.precision[k] = col ? static_cast<double>(r.confusion_counts[k][k]) / static_cast<double>(col) : nan;
    r.recall[k] = row ? static_cast<double>(r.confusion_counts[k][k]) / static_cast<double>(row) : nan;
    DirectionSpread& s = r.d_by_action[k];
    s.n = ds[k].size();
    if (ds[k].empty()) continue;
    double sum = 0;
    for (double v : ds[k]) sum += v;
    s.mean = sum / static_cast<double>(ds[k].size());
    s.min = *std::min_element(ds[k].begin(), ds[k].end());
    s.max = *std::max_element(ds[k].begin(), ds[k].end());
  }
}

}  // namespace

double mahalanobis2(const Estimate& e, const GroundTruth& truth) {
  const Eigen::Matrix2d& C = e.covariance_m2;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!is_finite_spd(C)) return nan;
  const Eigen::LLT<Eigen::Matrix2d> llt(C);
  const Eigen::Vector2d r = e.position_world_m - Eigen::Vector2d(truth.x_m, truth.y_m);
  return r.dot(llt.solve(r));
}

ResultRow compute_result(const std::string& estimator, const std::string& protocol, const std::string& condition,
                         const std::vector<const Prediction*>& rows, bool range_only) {
  ResultRow r;
  r.estimator = estimator;
  r.protocol = protocol;
  r.condition = condition;
  r.n = rows.size();
  std::vector<const Prediction*> valid;
  std::vector<double> ex, ey, ed, lat, crlb2;
  double pos2 = 0, crlb_pos2 = 0;
  std::size_t covered = 0, crlb_n = 0;
  for (const Prediction* p : rows) {
    lat.push_back(p->estimate.timings.total_ms);
    if (p->estimate.internal_error()) ++r.internal_errors;
    if (!p->estimate.valid) continue;
    valid.push_back(p);
    const Eigen::Vector2d err = p->estimate.position_world_m - Eigen::Vector2d(p->truth.x_m, p->truth.y_m);
    ex.push_back(err.x() / 2.0);
    ey.push_back(err.y() / 4.0);
    ed.push_back(p->estimate.d - p->truth.d());
    pos2 += err.squaredNorm();
    const double m2 = mahalanobis2(p->estimate, p->truth);
    if (inside_95_ellipse(m2)) ++covered;
    if (range_only && p->crlb_m) {
      crlb2.push_back(*p->crlb_m * *p->crlb_m);
      crlb_pos2 += err.squaredNorm();
      ++crlb_n;
    }
  }
  r.n_valid = valid.size();
  if (r.n > 0) r.valid_fraction = static_cast<double>(r.n_valid) / static_cast<double>(r.n);
  r.px = stats(ex);
  r.py = stats(ey);
  r.d = stats(ed);
  if (!valid.empty()) {
    r.position_rmse_m = std::sqrt(pos2 / static_cast<double>(valid.size()));
    r.coverage95 = static_cast<double>(covered) / static_cast<double>(valid.size());
  }
  direction_metrics(r, valid);
  r.latency_median_ms = quantile(lat, 0.5);
  r.latency_p95_ms = quantile(lat, 0.95);
  if (range_only && crlb_n > 0) {
    double sum = 0;
    for (double v : crlb2) sum += v;
    r.crlb_m = std::sqrt(sum / static_cast<double>(crlb_n));
    // The ratio compares like with like: the RMSE over the same observations as the bound.
    r.rmse_over_crlb = std::sqrt(crlb_pos2 / static_cast<double>(crlb_n)) / *r.crlb_m;
  }
  return r;
}

namespace {

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json num(const std::optional<double>& v) { return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr); }

nlohmann::json row_json(const ResultRow& r) {
  using nlohmann::json;
  json confusion = json::array();
  for (std::size_t t = 0; t < 3; ++t) {
    std::size_t total = 0;
    for (std::size_t c = 0; c < 3; ++c) total += r.confusion_counts[t][c];
    json row = json::array();
    for (std::size_t c = 0; c < 3; ++c)
      row.push_back(total ? json(static_cast<double>(r.confusion_counts[t][c]) / static_cast<double>(total)) : json(nullptr));
    confusion.push_back(row);
  }
  json counts = json::array();
  for (const auto& row : r.confusion_counts) counts.push_back(row);
  json precision = json::array(), recall = json::array();
  for (std::size_t k = 0; k < 3; ++k) {
    precision.push_back(num(r.precision[k]));
    recall.push_back(num(r.recall[k]));
  }
  json by_action = json::object();
  const char* codes[] = {"L", "S", "R"};
  for (std::size_t k = 0; k < 3; ++k)
    by_action[codes[k]] = {{"n", r.d_by_action[k].n}, {"mean", num(r.d_by_action[k].mean)},
                           {"min", num(r.d_by_action[k].min)}, {"max", num(r.d_by_action[k].max)}};
  return {{"estimator", r.estimator},
          {"protocol", r.protocol},
          {"condition", r.condition},
          {"n", r.n},
          {"n_valid", r.n_valid},
          {"valid_fraction", num(r.valid_fraction)},
          {"px", {{"rmse", num(r.px.rmse)}, {"sd", num(r.px.sd)}}},
          {"py", {{"rmse", num(r.py.rmse)}, {"sd", num(r.py.sd)}}},
          {"d", {{"rmse", num(r.d.rmse)}, {"sd", num(r.d.sd)}}},
          {"position_rmse_m", num(r.position_rmse_m)},
          {"direction",
           {{"accuracy", num(r.direction_accuracy)}, {"confusion", confusion}, {"confusion_counts", counts},
            {"precision", precision}, {"recall", recall}, {"d_by_action", by_action}}},
          {"coverage95", num(r.coverage95)},
          {"latency_ms", {{"median", num(r.latency_median_ms)}, {"p95", num(r.latency_p95_ms)}}},
          {"crlb_m", num(r.crlb_m)},
          {"rmse_over_crlb", num(r.rmse_over_crlb)},
          {"internal_errors", r.internal_errors}};
}

}  // namespace

std::string metrics_json(const std::string& name, const std::vector<ResultRow>& rows) {
  nlohmann::json j = {{"schema", "trifuse.metrics/1"}, {"experiment", name}, {"results", nlohmann::json::array()}};
  for (const auto& r : rows) j["results"].push_back(row_json(r));
  return j.dump(2) + "\n";
}

}  // namespace trifuse::eval
