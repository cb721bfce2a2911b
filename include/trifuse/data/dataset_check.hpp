// check_dataset: finds every problem of a dataset directory (missing or truncated files, bad
// numbers and timestamps, undecodable images, incomplete case.yaml, sensor indices and pressure
// columns that do not fit the rig) and lists them all, each with its file and line.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "trifuse/core/problem.hpp"
#include "trifuse/data/data_problem.hpp"

namespace trifuse::data {

/// What check_dataset looks at.
struct CheckOptions {
  bool decode_images = true;     ///< decode images (existence is always checked)
  int image_sample_every = 1;    ///< decode every n-th frame of each case (1 = all)
  int max_problems = 0;          ///< stop after this many problems (0 = no limit)

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("decode_images", decode_images, "decode every checked image (false: check that files exist only)");
    v("image_sample_every", image_sample_every, "decode the images of every n-th frame");
    v("max_problems", max_problems, "stop after this many problems (0: no limit)");
  }
};

/// Called after each case is checked: (cases done, cases in all).
using CheckProgress = std::function<void(std::size_t done, std::size_t total)>;

/// Every problem of the dataset in `dir`, in file order; empty when the dataset is sound.
/// Throws ConfigError only for invalid options.
std::vector<DataProblem> check_dataset(const std::string& dir, const CheckOptions& options = {},
                                       const CheckProgress& progress = {});

}  // namespace trifuse::data
