#include "trifuse/data/observation_options.hpp"

#include <cmath>
#include <string>

namespace trifuse::data {

std::vector<Problem> ObservationOptions::validate() const {
  Problems p;
  p.require(pressure_window_samples >= 1, "pressure_window_samples",
            "must be >= 1 (got " + std::to_string(pressure_window_samples) + ")");
  p.require(std::isfinite(pressure_period_s) && pressure_period_s > 0, "pressure_period_s", "must be > 0");
  p.require(std::isfinite(max_range_age_s) && max_range_age_s >= 0, "max_range_age_s", "must be >= 0");
  p.require(range_history_pings >= 0 && range_history_pings <= 16, "range_history_pings",
            "must be in [0, 16] (got " + std::to_string(range_history_pings) + ")");
  return p.take();
}

}  // namespace trifuse::data
