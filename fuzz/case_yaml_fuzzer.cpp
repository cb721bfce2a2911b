// libFuzzer entry of the case_yaml target (fuzz/fuzz_targets.hpp says what it reads and checks).
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  trifuse::fuzz::targets().at("case_yaml")(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
