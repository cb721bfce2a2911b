#include "trifuse/eval/prediction.hpp"

#include <cmath>
#include <cstdio>

namespace trifuse::eval {

const char* const kPredictionsHeader =
    "estimator,protocol,case,frame,t_s,truth_x_m,truth_y_m,truth_direction,valid,x_m,y_m,cov_xx,cov_xy,cov_yy,"
    "p_l,p_s,p_r,d,latency_ms,beams_seeing,in_view,invalid_reason";

namespace {

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// RFC 4180 quoting when the field needs it.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

namespace {

// "<code>: <words>" (code: trifuse::to_string(InvalidReason), e.g. "bad_input: ..."), so a
// script can split a run's invalid rows by cause without parsing the words.
std::string invalid_reason_field(const Estimate& e) {
  return std::string(to_string(e.reason)) + ": " + e.invalid_reason;
}

}  // namespace

std::string prediction_csv_row(const Prediction& p) {
  const Estimate& e = p.estimate;
  const bool v = e.valid;
  const double nan = std::nan("");
  std::string s;
  s += csv_field(p.estimator) + "," + csv_field(p.protocol) + "," + csv_field(p.case_id) + "," + std::to_string(p.frame) +
       "," + num(p.t_s) + "," + num(p.truth.x_m) + "," + num(p.truth.y_m) + "," + to_code(p.truth.direction) + "," +
       (v ? "1" : "0") + ",";
  s += num(v ? e.position_world_m.x() : nan) + "," + num(v ? e.position_world_m.y() : nan) + ",";
  s += num(v ? e.covariance_m2(0, 0) : nan) + "," + num(v ? e.covariance_m2(0, 1) : nan) + "," +
       num(v ? e.covariance_m2(1, 1) : nan) + ",";
  s += num(v ? e.direction_prob[0] : nan) + "," + num(v ? e.direction_prob[1] : nan) + "," +
       num(v ? e.direction_prob[2] : nan) + "," + num(v ? e.d : nan) + ",";
  s += num(e.timings.total_ms) + "," + std::to_string(p.beams_seeing) + "," + num(p.in_view) + "," +
       csv_field(v ? std::string() : invalid_reason_field(e));
  return s;
}

std::string predictions_csv(const std::vector<Prediction>& rows) {
  std::string out = std::string(kPredictionsHeader) + "\n";
  for (const auto& r : rows) out += prediction_csv_row(r) + "\n";
  return out;
}

std::string estimates_table(const std::vector<Prediction>& rows) {
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%-16s %5s %7s %6s %6s %2s | %5s %6s %6s %7s %6s %6s %5s %5s %5s %8s  %s\n", "case",
                "frame", "t_s", "x_m", "y_m", "d", "valid", "x_m", "y_m", "error_m", "sd_x_m", "sd_y_m", "P(L)", "P(S)",
                "P(R)", "ms", "from / why not");
  out += buf;
  for (const Prediction& p : rows) {
    const Estimate& e = p.estimate;
    std::snprintf(buf, sizeof buf, "%-16s %5zu %7.2f %6.3f %6.3f %2s | ", p.case_id.c_str(), p.frame, p.t_s, p.truth.x_m,
                  p.truth.y_m, to_code(p.truth.direction));
    out += buf;
    if (e.valid) {
      const Eigen::Vector2d err = e.position_world_m - Eigen::Vector2d(p.truth.x_m, p.truth.y_m);
      std::snprintf(buf, sizeof buf, "%5s %6.3f %6.3f %7.3f %6.3f %6.3f %5.2f %5.2f %5.2f %8.3f  %s\n", "yes",
                    e.position_world_m.x(), e.position_world_m.y(), err.norm(), std::sqrt(e.covariance_m2(0, 0)),
                    std::sqrt(e.covariance_m2(1, 1)), e.direction_prob[0], e.direction_prob[1], e.direction_prob[2],
                    e.timings.total_ms, e.modalities.to_string().c_str());
    } else {
      std::snprintf(buf, sizeof buf, "%5s %6s %6s %7s %6s %6s %5s %5s %5s %8.3f  %s\n", "no", "", "", "", "", "", "", "",
                    "", e.timings.total_ms, invalid_reason_field(e).c_str());
    }
    out += buf;
  }
  return out;
}

}  // namespace trifuse::eval
