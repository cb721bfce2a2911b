// Fuzz target: the rig loader (SensorRig::from_yaml, as for configs/rigs/*.yaml). A rig that
// loads must also write and load back unchanged (scripts/fuzz.sh).
#include <cstdio>

#include "fuzz_support.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/sensor_rig.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace trifuse;
  const std::string text(reinterpret_cast<const char*>(data), size);
  SensorRig rig;
  try {
    rig = SensorRig::from_yaml(config::load_string(text, "rig.yaml"), "rig.yaml");
  } catch (const Error& e) {
    fuzz::require_names(e, {"rig.yaml"});
    return 0;
  }
  const std::string written = config::dump(rig.to_yaml());
  try {
    const SensorRig again = SensorRig::from_yaml(config::load_string(written, "written.yaml"), "written.yaml");
    if (config::dump(again.to_yaml()) != written) {
      std::fprintf(stderr, "the rig does not survive a write and read:\n%s\n", written.c_str());
      std::abort();
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "a loaded rig, written, does not load again: %s\n%s\n", e.what(), written.c_str());
    std::abort();
  }
  return 0;
}
