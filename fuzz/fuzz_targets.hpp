// The body of every fuzz target, one function each, so that libFuzzer (fuzz/*_fuzzer.cpp) and
// the regression test (tests/data/fuzz_regression_test.cpp, replaying tests/data/
// fuzz_regressions/<target>/*) run the same code. Each takes the input bytes; a reader that
// throws anything but a trifuse error naming its source, crashes, or breaks a stated property
// is a finding.
#pragma once

#include <algorithm>
#include <functional>
#include <map>
#include <string>

#include "case_file_fuzz.hpp"
#include "fuzz_support.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/sim/sim_config.hpp"

namespace trifuse::fuzz {

/// dataset.yaml, through DatasetReader (and each case it lists) and check_dataset.
inline void dataset_yaml(const std::string& bytes) {
  const std::string dataset = scratch_dataset();
  const RestoreOnExit restore({"dataset.yaml"});
  write_bytes(dataset + "/dataset.yaml", bytes);
  data::CheckOptions check;
  check.decode_images = false;
  check.max_problems = 64;
  for (const auto& p : data::check_dataset(dataset, check))
    if (p.file.empty()) finding("a problem names no file: " + p.to_string());
  try {
    const data::DatasetReader reader(dataset);
    const auto& ids = reader.case_ids();
    for (std::size_t i = 0; i < std::min<std::size_t>(ids.size(), 4); ++i) {
      try {
        (void)reader.open_case(ids[i]);
      } catch (const Error& e) {
        require_names(e, {dataset});
      }
    }
  } catch (const Error& e) {
    require_names(e, {dataset});
  }
}

/// The rig loader (SensorRig::from_yaml, as for configs/rigs/*.yaml). A rig that loads must
/// also write and load back unchanged.
inline void rig(const std::string& bytes) {
  SensorRig r;
  try {
    r = SensorRig::from_yaml(config::load_string(bytes, "rig.yaml"), "rig.yaml");
  } catch (const Error& e) {
    require_names(e, {"rig.yaml"});
    return;
  }
  const std::string written = config::dump(r.to_yaml());
  try {
    const SensorRig again = SensorRig::from_yaml(config::load_string(written, "written.yaml"), "written.yaml");
    if (config::dump(again.to_yaml()) != written) finding("the rig does not survive a write and read:\n" + written);
  } catch (const Error& e) {
    finding("a loaded rig, written, does not load again: " + std::string(e.what()) + "\n" + written);
  }
}

/// The config loader with --set overrides, as `trifuse simulate CONFIG --set ...` runs it
/// (SimConfig::load). Input: the YAML file, then a NUL byte and one assignment a line. A
/// config that loads must also write and load back unchanged.
inline void sim_config(const std::string& bytes) {
  std::vector<std::string> overrides;
  const std::string file = split_overrides(bytes, overrides);
  const std::string path = scratch_dataset() + "/sim.yaml";
  write_bytes(path, file);
  sim::SimConfig c;
  try {
    c = sim::SimConfig::load(path, overrides);
  } catch (const Error& e) {
    require_names(e, {path, "--set"});
    return;
  }
  const std::string written = config::dump(c.to_yaml());
  try {
    const auto again = sim::SimConfig::from_yaml(config::load_string(written, "written.yaml"), "written.yaml");
    if (config::dump(again.to_yaml()) != written) finding("the config does not survive a write and read:\n" + written);
  } catch (const Error& e) {
    finding("a loaded config, written, does not load again: " + std::string(e.what()) + "\n" + written);
  }
}

/// Every target by name (the name of its fuzz/<name>_fuzzer.cpp).
inline const std::map<std::string, std::function<void(const std::string&)>>& targets() {
  static const std::map<std::string, std::function<void(const std::string&)>> t = {
      {"dataset_yaml", dataset_yaml},
      {"case_yaml", [](const std::string& b) { fuzz_case_file("case.yaml", b, false); }},
      {"acoustic_csv", [](const std::string& b) { fuzz_case_file("acoustic.csv", b, true); }},
      {"pressure_csv", [](const std::string& b) { fuzz_case_file("pressure.csv", b, true); }},
      {"frames_csv", [](const std::string& b) { fuzz_case_file("frames.csv", b, true); }},
      {"rig", rig},
      {"sim_config", sim_config},
  };
  return t;
}

}  // namespace trifuse::fuzz
