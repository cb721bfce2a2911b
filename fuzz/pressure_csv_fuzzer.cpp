// Fuzz target: pressure.csv of a dataset case, through check_dataset and CaseReader (scripts/fuzz.sh).
#include "case_file_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return trifuse::fuzz::fuzz_case_file("pressure.csv", std::string(reinterpret_cast<const char*>(data), size), true);
}
