// The body shared by the case-file fuzz targets: the fuzzed bytes replace one file of the
// fixture's case c0; then the checker (every problem) and the reader (first problem, then
// every observation of the case) must either succeed or report a trifuse error naming a file.
#pragma once

#include <algorithm>
#include <string>

#include "fuzz_support.hpp"
#include "trifuse/data/case_reader.hpp"
#include "trifuse/data/dataset_check.hpp"
#include "trifuse/data/dataset_reader.hpp"

namespace trifuse::fuzz {

/// Data lines of a CSV as the reader counts them (non-empty lines after the header), and those
/// whose second field is "1" (still-water rows of pressure.csv).
struct CsvCounts {
  long long rows = 0;
  long long still = 0;
};

inline CsvCounts count_rows(const std::string& text) {
  CsvCounts c;
  std::size_t pos = 0;
  bool header = true;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (header) {
      header = false;
      continue;
    }
    if (line.empty()) continue;
    ++c.rows;
    const std::size_t comma = line.find(',');
    if (comma != std::string::npos && line.compare(comma + 1, 2, "1,") == 0) ++c.still;
  }
  return c;
}

/// case.yaml of the fixture with the declared row counts of the current CSVs, so that the
/// reader gets past the count check and on to building observations.
inline std::string case_yaml_for(const std::string& dir) {
  const auto frames = count_rows(read_bytes(dir + "/frames.csv"));
  const auto acoustic = count_rows(read_bytes(dir + "/acoustic.csv"));
  const auto pressure = count_rows(read_bytes(dir + "/pressure.csv"));
  std::string y = read_bytes(fixture_path("cases/c0/case.yaml"));
  y = y.substr(0, y.find("camera:"));
  y += "camera:\n  index: frames.csv\n  frames: " + std::to_string(frames.rows) + "\n";
  y += "acoustic:\n  file: acoustic.csv\n  rows: " + std::to_string(acoustic.rows) + "\n";
  y += "pressure:\n  file: pressure.csv\n  rows: " + std::to_string(pressure.rows) +
       "\n  still_rows: " + std::to_string(pressure.still) + "\n";
  return y;
}

/// Reads case c0 through the public API: the checker, then the reader and its observations.
inline void exercise_case(const std::string& dataset) {
  data::CheckOptions check;
  check.decode_images = false;
  for (const auto& p : data::check_dataset(dataset, check))
    if (p.file.empty()) finding("a problem names no file: " + p.to_string());
  static const SensorRig rig = data::DatasetReader(fixture_path("")).header().rig;
  try {
    const data::CaseReader reader(dataset, "c0", rig);
    data::ObservationOptions o;
    o.load_images = false;
    o.pressure_window_samples = 4;
    const std::size_t frames = std::min<std::size_t>(reader.frame_count(), 64);
    for (std::size_t f = 0; f < frames; ++f) {
      (void)reader.observation(f, o);
      (void)reader.truth_at(reader.frame_time_s(f));
    }
    if (reader.has_baseline()) (void)reader.baseline_pa();
  } catch (const trifuse::Error& e) {
    require_names(e, {dataset});
  }
}

/// Replaces cases/c0/<file> with `bytes` (adjusting case.yaml's counts when `fit_counts`),
/// reads the case, and restores the fixture.
inline int fuzz_case_file(const std::string& file, const std::string& bytes, bool fit_counts) {
  const std::string dataset = scratch_dataset();
  const std::string dir = dataset + "/cases/c0";
  const RestoreOnExit restore({"cases/c0/" + file, "cases/c0/case.yaml"});
  write_bytes(dir + "/" + file, bytes);
  if (fit_counts) write_bytes(dir + "/case.yaml", case_yaml_for(dir));
  exercise_case(dataset);
  return 0;
}

}  // namespace trifuse::fuzz
