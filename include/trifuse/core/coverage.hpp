// Coverage of 2-D position covariances: whether the truth lies inside an estimate's 95 % error
// ellipse, and the covariance scale that puts a set of errors inside theirs. One definition for
// the estimators' calibrations and the harness's coverage95.
#pragma once

#include <vector>

namespace trifuse {

/// The chi-square 95 % point with 2 degrees of freedom, -2 ln 0.05: an honest 2-D covariance C
/// holds 95 % of its errors e within e' C^-1 e <= kChi2TwoDof95.
inline constexpr double kChi2TwoDof95 = 5.991464547107979;

/// True when an error with Mahalanobis^2 `d2` lies inside the 95 % ellipse.
inline bool inside_95_ellipse(double d2) { return d2 <= kChi2TwoDof95; }

/// The factor s for which a share `share` of the errors, given by their Mahalanobis^2 `d2`
/// against covariances C, lies inside the 95 % ellipse of s C: the nearest-rank `share`
/// quantile of d2 (the smallest value with at least that share at or below it) over
/// kChi2TwoDof95. 1 when `d2` is empty; callers decide how few errors are too few, and clamp.
double scale_to_cover(std::vector<double> d2, double share = 0.95);

}  // namespace trifuse
