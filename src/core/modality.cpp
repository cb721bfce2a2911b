#include "trifuse/core/modality.hpp"

namespace trifuse {

const char* to_string(Modality m) {
  switch (m) {
    case Modality::kCamera: return "camera";
    case Modality::kAcoustic: return "acoustic";
    case Modality::kPressure: return "pressure";
  }
  return "unknown";
}

std::optional<Modality> parse_modality(const std::string& name) {
  for (Modality m : {Modality::kCamera, Modality::kAcoustic, Modality::kPressure})
    if (name == to_string(m)) return m;
  return std::nullopt;
}

std::string Modalities::to_string() const {
  std::string out;
  for (Modality m : {Modality::kCamera, Modality::kAcoustic, Modality::kPressure})
    if (contains(m)) out += (out.empty() ? "" : "+") + std::string(trifuse::to_string(m));
  return out.empty() ? "none" : out;
}

}  // namespace trifuse
