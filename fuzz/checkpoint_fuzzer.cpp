// libFuzzer entry of the checkpoint target (fuzz/checkpoint_fuzz.hpp says what it reads and checks).
#include "checkpoint_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  trifuse::fuzz::checkpoint(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
