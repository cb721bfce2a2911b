// Range consensus: one reading per ranger from its latest pings, robust to the isolated outlier,
// dropout or crosstalk ghost a single ping carries (2-3 % of pings each in the pool). A reading
// that a majority of the ranger's fresh pings agree on replaces the latest one.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "trifuse/core/observation.hpp"
#include "trifuse/core/problem.hpp"

namespace trifuse {

/// How consensus_ranges() combines each ranger's latest and previous pings.
struct RangeConsensusOptions {
  double agreement_m = 0.05;  ///< pings within this of each other agree [m]
  double max_age_s = 0.5;     ///< pings older than this take no part [s]

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("agreement_m", agreement_m, "pings of one ranger within this of each other agree [m]");
    v("max_age_s", max_age_s, "pings older than this take no part in the consensus [s]");
  }
};

/// Each ranger's reading from its latest ping and its previous ones (RangeReadings::previous_*),
/// those fresh within max_age_s: when more than half of them agree on an echo (within
/// agreement_m of one of them), the median of those, aged as their newest; when more than half
/// heard no echo, no echo (NaN) with the latest ping's age; otherwise the latest ping. Without
/// previous pings the readings come back unchanged. The result has no previous pings.
/// Returns the reason instead when the previous pings' shape does not match the readings or one
/// of them is infinite or negative.
std::optional<std::string> consensus_ranges(const RangeReadings& in, const RangeConsensusOptions& options,
                                            RangeReadings& out);

}  // namespace trifuse
