// libFuzzer entry of the frames_csv target (fuzz/fuzz_targets.hpp says what it reads and checks).
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  trifuse::fuzz::targets().at("frames_csv")(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
