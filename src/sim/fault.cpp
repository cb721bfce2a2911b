#include "trifuse/sim/fault.hpp"

#include <algorithm>

namespace trifuse::sim {

bool Fault::applies_to(const std::string& case_id) const {
  return cases.empty() || std::find(cases.begin(), cases.end(), case_id) != cases.end();
}

std::vector<Problem> Fault::validate() const {
  Problems p;
  p.require(sensor >= 0, "sensor", "must be >= 0");
  p.require(start_s >= 0, "start_s", "must be >= 0");
  p.require(end_s > start_s, "end_s", "must be > start_s");
  return p.take();
}

}  // namespace trifuse::sim
