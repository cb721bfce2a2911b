// libFuzzer entry of the pressure_csv target (fuzz/fuzz_targets.hpp says what it reads and checks).
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  trifuse::fuzz::targets().at("pressure_csv")(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
