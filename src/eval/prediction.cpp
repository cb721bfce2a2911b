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

}  // namespace trifuse::eval
