#include "trifuse/core/range_consensus.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "trifuse/core/config.hpp"

namespace trifuse {

std::vector<Problem> RangeConsensusOptions::validate() const {
  Problems p;
  p.require(std::isfinite(agreement_m) && agreement_m >= 0, "agreement_m",
            "must be >= 0 (got " + format_number(agreement_m) + ")");
  p.require(std::isfinite(max_age_s) && max_age_s > 0, "max_age_s", "must be > 0 (got " + format_number(max_age_s) + ")");
  return p.take();
}

namespace {

struct Ping {
  double range_m;  // NaN: no echo
  double age_s;
};

// One ranger's consensus over its fresh pings (the latest first).
Ping consensus(const std::vector<Ping>& pings, double agreement_m) {
  const std::size_t n = pings.size();
  std::size_t silent = 0;
  for (const Ping& p : pings) silent += std::isnan(p.range_m) ? 1 : 0;
  if (2 * silent > n) return {std::numeric_limits<double>::quiet_NaN(), pings.front().age_s};
  // The largest group of echoes within agreement_m of one of them; the earliest centre wins ties.
  const auto agrees = [&](const Ping& p, double centre_m) { return std::abs(p.range_m - centre_m) <= agreement_m; };
  double centre = 0.0;
  std::size_t most = 0;
  for (const Ping& c : pings) {
    const auto count = static_cast<std::size_t>(
        std::count_if(pings.begin(), pings.end(), [&](const Ping& p) { return agrees(p, c.range_m); }));
    if (count > most) most = count, centre = c.range_m;  // NaN agrees with nothing, itself included
  }
  if (2 * most <= n) return pings.front();
  double newest = std::numeric_limits<double>::infinity();
  std::vector<double> r;
  for (const Ping& p : pings)
    if (agrees(p, centre)) r.push_back(p.range_m), newest = std::min(newest, p.age_s);
  std::sort(r.begin(), r.end());
  const std::size_t m = r.size() / 2;
  return {r.size() % 2 ? r[m] : 0.5 * (r[m - 1] + r[m]), newest};
}

}  // namespace

std::optional<std::string> consensus_ranges(const RangeReadings& in, const RangeConsensusOptions& options,
                                            RangeReadings& out) {
  const Eigen::Index rangers = in.range_m.size();
  const Eigen::MatrixXd& pr = in.previous_range_m;
  const Eigen::MatrixXd& pa = in.previous_age_s;
  out.range_m = in.range_m;
  out.age_s = in.age_s;
  out.previous_range_m.resize(0, 0);
  out.previous_age_s.resize(0, 0);
  if (pr.size() == 0 && pa.size() == 0) return std::nullopt;
  if (pr.rows() != rangers || pa.rows() != pr.rows() || pa.cols() != pr.cols())
    return "previous pings are " + std::to_string(pr.rows()) + " x " + std::to_string(pr.cols()) + " with ages " +
           std::to_string(pa.rows()) + " x " + std::to_string(pa.cols()) + ", expected " + std::to_string(rangers) +
           " rows of both";
  if (in.age_s.size() != rangers) return "previous pings need the latest pings' ages";
  for (Eigen::Index i = 0; i < rangers; ++i) {
    std::vector<Ping> pings;
    if (std::isfinite(in.age_s[i]) && in.age_s[i] <= options.max_age_s) pings.push_back({in.range_m[i], in.age_s[i]});
    for (Eigen::Index k = 0; k < pr.cols(); ++k) {
      const double r = pr(i, k), a = pa(i, k);
      if (std::isinf(r) || r < 0)
        return "ranger " + std::to_string(i) + "'s previous ping " + std::to_string(k) + " reads " + format_number(r);
      if (std::isinf(a) || a < 0)
        return "ranger " + std::to_string(i) + "'s previous ping " + std::to_string(k) + " has an invalid age";
      if (std::isnan(a) || a > options.max_age_s || pings.empty()) continue;
      pings.push_back({r, a});
    }
    if (pings.size() < 2) continue;
    const Ping c = consensus(pings, options.agreement_m);
    out.range_m[i] = c.range_m;
    out.age_s[i] = c.age_s;
  }
  return std::nullopt;
}

}  // namespace trifuse
