#include "trifuse/core/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace trifuse {

double scale_to_cover(std::vector<double> d2, double share) {
  if (d2.empty()) return 1.0;
  const double n = static_cast<double>(d2.size());
  const double rank = std::ceil(std::clamp(share, 0.0, 1.0) * n - 1e-9);  // 1-based nearest rank
  const auto k = static_cast<std::size_t>(std::clamp(rank, 1.0, n)) - 1;
  std::nth_element(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(k), d2.end());
  return d2[k] / kChi2TwoDof95;
}

}  // namespace trifuse
