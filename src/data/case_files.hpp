// Parsing of one case's files (case.yaml and the CSVs), shared by CaseReader (which stops at
// the first problem) and check_dataset (which lists them all). Internal to the data layer.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "trifuse/core/case_sink.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/data/case_series.hpp"
#include "trifuse/data/data_problem.hpp"

namespace trifuse::data::detail {

/// Receives each problem found. CaseReader's throws DataError; the checker's collects.
using Report = std::function<void(const DataProblem&)>;

/// Everything of a case but its images, as far as it could be read.
struct CaseData {
  bool header_ok = false;         ///< case.yaml was read
  CaseHeader header;
  std::vector<FrameRow> frames;   ///< well-formed rows only
  std::vector<int> frame_lines;   ///< frames.csv line of each entry of `frames`
  std::vector<RangeRow> acoustic;
  std::vector<PressureRow> pressure;
  std::vector<TruthRow> truth;
};

/// Reads case `id` of the dataset in `dataset_dir` (every file but the images), reporting each
/// problem (missing files, truncation, bad numbers and timestamps, missing keys, sensor indices
/// and pressure columns that do not fit `rig`). Keeps going after a problem unless `report`
/// throws.
CaseData load_case(const std::string& dataset_dir, const std::string& id, const SensorRig& rig,
                   const Report& report);

}  // namespace trifuse::data::detail
