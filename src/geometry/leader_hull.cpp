#include "trifuse/geometry/leader_hull.hpp"

#include <cmath>
#include <string>

namespace trifuse::geometry {

namespace {
void positive(Problems& p, const char* key, double v, double max) {
  p.require(std::isfinite(v) && v > 0 && v <= max, key,
            "must be in (0, " + format_number(max) + "] m (got " + format_number(v) + ")");
}
}  // namespace

std::vector<Problem> LeaderHullOptions::validate() const {
  Problems p;
  positive(p, "hull_diameter_m", hull_diameter_m, 2.0);
  positive(p, "hull_length_m", hull_length_m, 5.0);
  p.require(std::isfinite(hull_start_m) && std::abs(hull_start_m) <= 1.0, "hull_start_m",
            "must be within [-1, 1] m (got " + format_number(hull_start_m) + ")");
  positive(p, "propeller_diameter_m", propeller_diameter_m, 1.0);
  p.require(std::isfinite(thruster_spacing_m) && thruster_spacing_m >= 0 && thruster_spacing_m <= 2.0,
            "thruster_spacing_m", "must be in [0, 2] m (got " + format_number(thruster_spacing_m) + ")");
  positive(p, "thruster_length_m", thruster_length_m, 2.0);
  p.require(std::isfinite(post_lateral_m) && post_lateral_m >= 0 && post_lateral_m <= 2.0, "post_lateral_m",
            "must be in [0, 2] m (got " + format_number(post_lateral_m) + ")");
  p.require(std::isfinite(post_along_m) && std::abs(post_along_m) <= 2.0, "post_along_m",
            "must be within [-2, 2] m (got " + format_number(post_along_m) + ")");
  positive(p, "post_diameter_m", post_diameter_m, 0.5);
  return p.take();
}

}  // namespace trifuse::geometry
