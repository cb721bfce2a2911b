// GroundTruth: the leader's true state, as a dataset records it.
#pragma once

#include "trifuse/core/direction.hpp"

namespace trifuse {

/// The leader's true state at one instant, in the world frame.
struct GroundTruth {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;  ///< from +y toward -x (a left turn is positive)
  Direction direction = Direction::kStraight;

  double px_n() const { return x_m / 2.0; }
  double py_n() const { return y_m / 4.0; }
  double d() const { return direction_scalar(direction); }
};

}  // namespace trifuse
