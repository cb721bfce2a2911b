// The immutable geometry a WakeFitEstimator and its clones share (private header).
#pragma once

#include "wake_jet_model.hpp"
#include "trifuse/geometry/wake_fit.hpp"

namespace trifuse::geometry {

struct WakeFitEstimator::Geometry {
  wake::PortGeometry ports;
};

}  // namespace trifuse::geometry
