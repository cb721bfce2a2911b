// Fuzz target: dataset.yaml, through DatasetReader (and each case it lists) and check_dataset
// (scripts/fuzz.sh).
#include <algorithm>

#include "case_file_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace trifuse;
  const std::string dataset = fuzz::scratch_dataset();
  fuzz::write_bytes(dataset + "/dataset.yaml", std::string(reinterpret_cast<const char*>(data), size));
  data::CheckOptions check;
  check.decode_images = false;
  check.max_problems = 64;
  for (const auto& p : data::check_dataset(dataset, check))
    if (p.file.empty()) std::abort();
  try {
    const data::DatasetReader reader(dataset);
    const auto& ids = reader.case_ids();
    for (std::size_t i = 0; i < std::min<std::size_t>(ids.size(), 4); ++i) {
      try {
        (void)reader.open_case(ids[i]);
      } catch (const Error& e) {
        fuzz::require_names(e, {dataset});
      }
    }
  } catch (const Error& e) {
    fuzz::require_names(e, {dataset});
  }
  fuzz::restore("dataset.yaml");
  return 0;
}
