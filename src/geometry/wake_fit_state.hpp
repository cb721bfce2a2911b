// The immutable geometry a WakeFitEstimator and its clones share (private header).
#pragma once

#include "wake_jet_model.hpp"
#include "trifuse/geometry/wake_fit.hpp"

namespace trifuse::geometry {

struct WakeFitEstimator::Geometry {
  wake::PortGeometry ports;
  /// The detection threshold of the options (fit() keeps the false-alarm rate and the terms).
  double detection_threshold = 0.0;
};

}  // namespace trifuse::geometry
