#include "trifuse/core/estimate.hpp"

#include <cmath>

#include <Eigen/Dense>

#include <algorithm>

namespace trifuse {

bool is_finite_spd(const Eigen::Matrix2d& C) {
  if (!C.allFinite() || std::abs(C(0, 1) - C(1, 0)) > 1e-9 * (std::abs(C(0, 0)) + std::abs(C(1, 1)))) return false;
  return C(0, 0) > 0 && C.determinant() > 0;  // Sylvester's criterion for 2x2
}

const char* to_string(InvalidReason r) {
  switch (r) {
    case InvalidReason::kNone: return "none";
    case InvalidReason::kMissingModality: return "missing_modality";
    case InvalidReason::kBadInput: return "bad_input";
    case InvalidReason::kNotDetected: return "not_detected";
    case InvalidReason::kNotReady: return "not_ready";
    case InvalidReason::kInternalError: return "internal_error";
  }
  return "unknown";
}

Estimate Estimate::invalid(std::string reason, InvalidReason code) {
  Estimate e;
  e.valid = false;
  e.reason = code == InvalidReason::kNone ? InvalidReason::kNotDetected : code;
  e.invalid_reason = std::move(reason);
  return e;
}

Direction Estimate::direction() const {
  const auto it = std::max_element(direction_prob.begin(), direction_prob.end());
  return static_cast<Direction>(it - direction_prob.begin());
}

}  // namespace trifuse
