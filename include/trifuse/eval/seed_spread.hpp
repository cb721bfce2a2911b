// Seed spread: estimators that differ only by a seed suffix (trimodal_net_s1, trimodal_net_s2,
// ...) summarized over their seeds (mean, SD, range), and the orderings an experiment expects
// (ReportOptions::orderings) judged against that spread: a difference smaller than the spread
// is a tie, not a ranking.
#pragma once

#include <string>

#include "trifuse/eval/bench.hpp"
#include "trifuse/eval/experiment_config.hpp"

namespace trifuse::eval {

/// `name` without a trailing `_s<digits>` (the seed suffix), e.g. "optical_net_s2" -> "optical_net".
std::string seed_group(const std::string& name);

/// The report.md section; "" when no estimator has more than one seed and no ordering is asked.
std::string seed_spread_markdown(const BenchResult& result, const ReportOptions& options);

}  // namespace trifuse::eval
