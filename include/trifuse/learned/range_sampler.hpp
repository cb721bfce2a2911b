// The paper's per-case Gaussian resampling of the ranges behind the heatmap (OAFM's "data
// preparation"): a case's readings of each ranger are filtered with the lower and upper
// thresholds, their mean mu_a and standard deviation sigma_a are taken, and every training or
// test sample draws its range r_a ~ N(mu_a, sigma_a^2). Selected with
// `oafm.acoustic_sampling: paper_gaussian`; the draws are deterministic in (seed, case, sample).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace trifuse::learned {

/// What one ranger read over one case, after the filter.
struct RangerStatistics {
  std::size_t readings = 0;  ///< observations seen (finite or not)
  std::size_t valid = 0;     ///< readings that passed the filter
  double mean_m = 0.0;       ///< mu_a of the valid readings
  double sigma_m = 0.0;      ///< sigma_a (sample standard deviation; 0 for one reading)
  bool sees_target = false;  ///< valid / readings >= the options' min_valid_fraction
};

/// Accumulates one case's readings, ranger by ranger (Welford's running mean and variance).
class CaseRangeStatistics {
 public:
  CaseRangeStatistics(std::size_t rangers, double lower_m, double upper_m);
  /// Adds one observation's readings (rig order; NaN where a ranger heard nothing). A vector of
  /// another size is ignored for the rangers it lacks.
  void add(const Eigen::VectorXd& range_m);
  /// The statistics; a ranger sees the target when at least `min_valid_fraction` of its readings
  /// passed the filter.
  std::vector<RangerStatistics> finish(double min_valid_fraction) const;

 private:
  double lower_m_, upper_m_;
  std::vector<std::size_t> readings_, valid_;
  std::vector<double> mean_, m2_;
};

/// Draws the ranges of one sample from its case's statistics.
class GaussianRangeSampler {
 public:
  explicit GaussianRangeSampler(std::uint64_t seed) : seed_(seed) {}
  /// r_j ~ N(mean_j, sigma_j^2) for every ranger that sees the target, NaN for the others.
  /// The same (seed, case_key, sample_index) always gives the same ranges.
  Eigen::VectorXd sample(const std::vector<RangerStatistics>& stats, std::uint64_t case_key,
                         std::uint64_t sample_index) const;

 private:
  std::uint64_t seed_;
};

/// A stable 64-bit key of a case id (FNV-1a), the same on every platform and run.
std::uint64_t case_key(const std::string& case_id);

}  // namespace trifuse::learned
