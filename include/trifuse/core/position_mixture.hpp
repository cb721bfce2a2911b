// The moment-matched Gaussian of a weighted mixture of 2-D position estimates: what an estimator
// reports when it keeps several hypotheses (headings, actions, prior components) apart.
#pragma once

#include <cstddef>

#include <Eigen/Core>

namespace trifuse {

/// Mean and covariance of the mixture sum_k w_k N(mean_of(k), cov_of(k)) for `n` components
/// whose `weight` sums to 1. A component of weight 0 takes no part (its covariance is not read).
template <class MeanOf, class CovOf>
void moment_match(std::size_t n, const double* weight, MeanOf mean_of, CovOf cov_of, Eigen::Vector2d& mean_m,
                  Eigen::Matrix2d& covariance_m2) {
  mean_m.setZero();
  covariance_m2.setZero();
  for (std::size_t k = 0; k < n; ++k)
    if (weight[k] > 0) mean_m += weight[k] * Eigen::Vector2d(mean_of(k));
  for (std::size_t k = 0; k < n; ++k) {
    if (!(weight[k] > 0)) continue;
    const Eigen::Vector2d d = Eigen::Vector2d(mean_of(k)) - mean_m;
    covariance_m2 += weight[k] * (Eigen::Matrix2d(cov_of(k)) + d * d.transpose());
  }
}

}  // namespace trifuse
