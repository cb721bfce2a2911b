// Protocols: how a dataset is split into the frames an estimator is fitted on and the frames it
// is tested on (docs/benchmark.md): the paper's random split, the blocked split with its guard
// gap, and unseen locations.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "trifuse/data/case_reader.hpp"
#include "trifuse/eval/experiment_config.hpp"

namespace trifuse::eval {

/// Frames of one case (ascending).
struct CaseFrames {
  std::size_t case_index = 0;  ///< into the dataset's case list
  std::vector<std::size_t> frames;
};

/// Training and test frames, each case listed at most once per side, in dataset order.
struct Split {
  std::vector<CaseFrames> train;
  std::vector<CaseFrames> test;
  std::size_t train_count() const;
  std::size_t test_count() const;
};

/// Splits `cases` (every case of a dataset, opened) as `spec` says. Random draws come from
/// `seed`; `pressure_window_s` is the span of an observation's pressure window (the blocked
/// split keeps it and the guard between training and test). Throws ConfigError when the protocol cannot hold on this data (a blocked split whose
/// guard gap does not fit in the cases' records, a location pattern that leaves a side empty).
Split make_split(const ProtocolSpec& spec, const std::vector<data::CaseReader>& cases, std::uint64_t seed,
                 double pressure_window_s);

/// Cross-dataset protocols: training frames from `train_cases` (all of them, or for `faults` the
/// paper split's training side), test frames from `test_cases` (all, the held-out locations, or
/// for `faults` the same split's test side of the case with the same id). `one_dataset`: the two
/// are one dataset, and training takes only the cases that are not tested (test_locations must
/// be held_out). Throws ConfigError when a `faults` test case has no clean twin, or a side is empty.
Split make_cross_split(const ProtocolSpec& spec, const std::vector<data::CaseReader>& train_cases,
                       const std::vector<data::CaseReader>& test_cases, std::uint64_t seed, bool one_dataset = false);

/// The grid location of every case: indices (ix, iy) into the sorted distinct x and y of the
/// cases' truths (rounded to the centimetre). Locations with the same (ix, iy) share a side.
std::vector<std::pair<int, int>> location_indices(const std::vector<data::CaseReader>& cases);

}  // namespace trifuse::eval
