#include "trifuse/core/observation.hpp"

namespace trifuse {

Modalities Observation::available() const {
  Modalities m;
  if (stereo) m |= Modality::kCamera;
  if (ranges) m |= Modality::kAcoustic;
  if (pressure) m |= Modality::kPressure;
  return m;
}

}  // namespace trifuse
