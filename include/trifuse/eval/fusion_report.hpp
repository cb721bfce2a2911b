// Fusion against its members, for report.md: for every fusion pipeline of the experiment (an
// estimator with `members:` or `member:`) whose members are also benchmarked on their own, the
// pipeline's position RMSE and valid share beside each member's, and a like-for-like comparison:
// the pipeline's RMSE over the observations where its best member is valid. When the pipeline
// is worse than its best member, these numbers say why (more observations answered, or a worse
// combination where both answered).
#pragma once

#include <string>

#include "trifuse/eval/bench.hpp"
#include "trifuse/eval/experiment_config.hpp"

namespace trifuse::eval {

/// The report.md section; "" when the experiment has no fusion pipeline with benchmarked members.
std::string fusion_vs_members_markdown(const ExperimentConfig& cfg, const BenchResult& result);

}  // namespace trifuse::eval
