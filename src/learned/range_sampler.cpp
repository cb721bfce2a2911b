#include "trifuse/learned/range_sampler.hpp"

#include <cmath>
#include <limits>

#include "trifuse/core/splitmix.hpp"

namespace trifuse::learned {

namespace {

/// A uniform in (0, 1) from 53 bits of `bits`.
double unit_open(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

/// A standard normal draw (Box-Muller) from two independent 64-bit values.
double standard_normal(std::uint64_t a, std::uint64_t b) {
  constexpr double kTwoPi = 6.283185307179586476925;
  return std::sqrt(-2.0 * std::log(unit_open(a))) * std::cos(kTwoPi * unit_open(b));
}

}  // namespace

CaseRangeStatistics::CaseRangeStatistics(std::size_t rangers, double lower_m, double upper_m)
    : lower_m_(lower_m), upper_m_(upper_m), readings_(rangers, 0), valid_(rangers, 0), mean_(rangers, 0.0),
      m2_(rangers, 0.0) {}

void CaseRangeStatistics::add(const Eigen::VectorXd& range_m) {
  for (std::size_t j = 0; j < readings_.size() && j < static_cast<std::size_t>(range_m.size()); ++j) {
    ++readings_[j];
    const double r = range_m[static_cast<Eigen::Index>(j)];
    if (!std::isfinite(r) || r < lower_m_ || r > upper_m_) continue;
    ++valid_[j];
    const double delta = r - mean_[j];
    mean_[j] += delta / static_cast<double>(valid_[j]);
    m2_[j] += delta * (r - mean_[j]);
  }
}

std::vector<RangerStatistics> CaseRangeStatistics::finish(double min_valid_fraction) const {
  std::vector<RangerStatistics> out(readings_.size());
  for (std::size_t j = 0; j < out.size(); ++j) {
    auto& s = out[j];
    s.readings = readings_[j];
    s.valid = valid_[j];
    s.mean_m = valid_[j] > 0 ? mean_[j] : std::numeric_limits<double>::quiet_NaN();
    s.sigma_m = valid_[j] > 1 ? std::sqrt(m2_[j] / static_cast<double>(valid_[j] - 1)) : 0.0;
    s.sees_target = valid_[j] > 0 && static_cast<double>(valid_[j]) >=
                                         min_valid_fraction * static_cast<double>(readings_[j]);
  }
  return out;
}

Eigen::VectorXd GaussianRangeSampler::sample(const std::vector<RangerStatistics>& stats, std::uint64_t case_key,
                                             std::uint64_t sample_index) const {
  Eigen::VectorXd r(static_cast<Eigen::Index>(stats.size()));
  const std::uint64_t base = splitmix64(splitmix64(splitmix64(seed_) ^ case_key) ^ sample_index);
  for (std::size_t j = 0; j < stats.size(); ++j) {
    const auto& s = stats[j];
    if (!s.sees_target) {
      r[static_cast<Eigen::Index>(j)] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    const std::uint64_t a = splitmix64(base ^ (2 * j + 1));
    const std::uint64_t b = splitmix64(base ^ (2 * j + 2) ^ 0x5bd1e995ULL);
    r[static_cast<Eigen::Index>(j)] = s.mean_m + s.sigma_m * standard_normal(a, b);
  }
  return r;
}

std::uint64_t case_key(const std::string& case_id) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char c : case_id) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace trifuse::learned
