// The Markdown report of a benchmark run (report.md): what was run, a one-paragraph answer
// (which estimator wins where), the comparison table, the paper's tables (Statistical Results;
// mean, lower and upper extrema of d; direction precision and recall) for every estimator, and
// the figures.
#pragma once

#include <string>
#include <vector>

#include "trifuse/eval/bench.hpp"
#include "trifuse/eval/experiment_config.hpp"

namespace trifuse::eval {

/// The answer paragraph alone: per protocol, the best valid estimator near, far and per row.
std::string report_answer(const BenchResult& result);

/// The whole report. `figures` are file names under figures/ to link (may be empty).
std::string report_markdown(const ExperimentConfig& config, const BenchResult& result,
                            const std::vector<std::string>& figures);

}  // namespace trifuse::eval
