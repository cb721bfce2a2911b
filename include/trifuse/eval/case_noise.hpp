// CaseNoise: the noise levels eval measures on one case's own raw data: each ranger's range
// noise (for the Cramer-Rao bound) and each port's still-water SD (for the wake condition).
#pragma once

#include <Eigen/Core>

#include "trifuse/data/case_reader.hpp"

namespace trifuse::eval {

/// Noise levels of one case, measured on its raw series.
struct CaseNoise {
  Eigen::VectorXd range_sigma_m;  ///< per ranger: 1.4826 x MAD of its echoes near their median; NaN if < 5
  Eigen::VectorXd still_sd_pa;    ///< per port: SD of the still-water samples about their mean; NaN if < 2
};

/// Measures a case: a ranger's noise from its finite readings within `window_m` of their median
/// (the target's echo when the target dominates, the wall's otherwise), robustly (MAD).
CaseNoise measure_case_noise(const data::CaseReader& c, std::size_t rangers, std::size_t ports, double window_m);

}  // namespace trifuse::eval
