// Fuzz target: the config loader with --set overrides, as `trifuse simulate CONFIG --set ...`
// runs it (SimConfig::load). Input: the YAML file, then a NUL byte and one assignment a line.
// A config that loads must also write and load back unchanged (scripts/fuzz.sh).
#include <cstdio>

#include "fuzz_support.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/sim/sim_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace trifuse;
  std::vector<std::string> overrides;
  const std::string file = fuzz::split_overrides(std::string(reinterpret_cast<const char*>(data), size), overrides);
  const std::string path = fuzz::scratch_dataset() + "/sim.yaml";
  fuzz::write_bytes(path, file);
  sim::SimConfig c;
  try {
    c = sim::SimConfig::load(path, overrides);
  } catch (const Error& e) {
    fuzz::require_names(e, {path, "--set"});
    return 0;
  }
  const std::string written = config::dump(c.to_yaml());
  try {
    const auto again = sim::SimConfig::from_yaml(config::load_string(written, "written.yaml"), "written.yaml");
    if (config::dump(again.to_yaml()) != written) {
      std::fprintf(stderr, "the config does not survive a write and read:\n%s\n", written.c_str());
      std::abort();
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "a loaded config, written, does not load again: %s\n%s\n", e.what(), written.c_str());
    std::abort();
  }
  return 0;
}
