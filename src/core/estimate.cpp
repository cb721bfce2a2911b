#include "trifuse/core/estimate.hpp"

#include <algorithm>

namespace trifuse {

Estimate Estimate::invalid(std::string reason) {
  Estimate e;
  e.valid = false;
  e.invalid_reason = std::move(reason);
  return e;
}

Direction Estimate::direction() const {
  const auto it = std::max_element(direction_prob.begin(), direction_prob.end());
  return static_cast<Direction>(it - direction_prob.begin());
}

}  // namespace trifuse
