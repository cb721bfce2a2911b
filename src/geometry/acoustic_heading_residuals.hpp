// The whole least-squares problem of one heading hypothesis as one fixed-parameter functor for
// ceres::TinySolver: the robustified range residuals of the associated echoes and the soft
// beam-cone constraints, over the leader's position (x, y) [m]. One small dense problem, no
// ceres::Problem to build per solve: the estimator's inner loop.
#pragma once

#include <cmath>
#include <vector>

#include <ceres/jet.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "acoustic_range_cost.hpp"
#include "trifuse/geometry/acoustic_trilateration.hpp"

namespace trifuse::geometry {

/// The robust loss as Ceres defines it: rho(s) of the squared normalized residual s, and rho'(s).
struct RobustLoss {
  AcousticLoss kind = AcousticLoss::kCauchy;
  double scale = 3.0;  ///< where the loss bends [sigma]

  template <class T>
  T rho(const T& s) const {
    using std::log;
    using std::sqrt;
    const double a2 = scale * scale;
    switch (kind) {
      case AcousticLoss::kCauchy: return T(a2) * log(T(1) + s / T(a2));
      case AcousticLoss::kHuber: return s <= T(a2) ? s : T(2.0 * scale) * sqrt(s) - T(a2);
      case AcousticLoss::kNone: break;
    }
    return s;
  }
  /// rho'(s): the weight of a residual in the Gauss-Newton normal equations.
  double rho_prime(double s) const {
    const double a2 = scale * scale;
    switch (kind) {
      case AcousticLoss::kCauchy: return 1.0 / (1.0 + s / a2);
      case AcousticLoss::kHuber: return s <= a2 ? 1.0 : scale / std::sqrt(s);
      case AcousticLoss::kNone: break;
    }
    return 1.0;
  }
  /// A residual r whose square is rho(r^2): least squares on it minimizes the robust cost.
  template <class T>
  T robustify(const T& r) const {
    using std::sqrt;
    const T s = r * r;
    if (s < T(1e-12)) return r;  // rho(s) = s (1 + O(s)) near zero for every loss here
    return r * sqrt(rho(s) / s);
  }
};

/// Residuals of one heading hypothesis: per associated echo the robustified EchoRangeCost, then
/// one BeamConeCost per cone constraint. Sized at run time (NumResiduals), two parameters.
struct HeadingResiduals {
  enum { NUM_PARAMETERS = 2 };
  std::vector<EchoRangeCost> ranges;
  std::vector<BeamConeCost> cones;
  /// Empty, or one per cone: the index of the range residual of the same ranger, part, depth and
  /// heading, whose nearest point the cone then reuses (-1: none; the cone computes its own).
  std::vector<int> cone_range;
  RobustLoss loss;
  HeadingAxes axes{0.0};  ///< of the heading every term shares

  /// Nearest points are shared only up to this many range residuals (kept on the stack).
  static constexpr std::size_t kMaxShared = 16;
  /// True when the range residuals' nearest points are kept for the cones (cone_range is set).
  bool shares() const { return cone_range.size() == cones.size() && ranges.size() <= kMaxShared; }
  /// The range residual whose nearest point cone k reuses, or -1.
  int shared_range(std::size_t k) const {
    if (!shares()) return -1;
    const int j = cone_range[k];
    return j >= 0 && static_cast<std::size_t>(j) < ranges.size() ? j : -1;
  }

  int NumResiduals() const { return static_cast<int>(ranges.size() + cones.size()); }

  template <class T>
  bool operator()(const T* position_xy, T* residual) const {
    const bool share = shares();
    T nearest[kMaxShared][3];
    for (std::size_t i = 0; i < ranges.size(); ++i) {
      T r;
      ranges[i].evaluate(position_xy, axes, &r, share ? nearest[i] : nullptr);
      residual[i] = loss.robustify(r);
    }
    for (std::size_t k = 0; k < cones.size(); ++k) {
      T* out = residual + ranges.size() + k;
      const int j = shared_range(k);
      if (j >= 0)
        cones[k].evaluate_nearest(nearest[j], out);
      else
        cones[k].evaluate(position_xy, axes, out);
    }
    return true;
  }

  /// The Jacobian pass: TinySolverAutoDiffFunction calls this with Jets (it is preferred over the
  /// template above). The same residuals, the range ones in doubles with their gradient in
  /// closed form (EchoRangeCost::evaluate_with_gradient) and the loss in Jets; a cone
  /// constraint goes through Jets only beyond its edge (zero, with a zero gradient, elsewhere).
  /// Equal to the template with Jets to rounding (a test keeps it so).
  bool operator()(const ceres::Jet<double, 2>* position_xy, ceres::Jet<double, 2>* residual) const {
    using Jet = ceres::Jet<double, 2>;
    const bool share = shares();
    const double xy[2] = {position_xy[0].a, position_xy[1].a};
    double nearest[kMaxShared][3], own[3];
    for (std::size_t i = 0; i < ranges.size(); ++i) {
      double g[2];
      Jet r(ranges[i].evaluate_with_gradient(xy, axes, g, share ? nearest[i] : own));
      r.v << g[0] * position_xy[0].v + g[1] * position_xy[1].v;
      residual[i] = loss.robustify(r);
    }
    for (std::size_t k = 0; k < cones.size(); ++k) {
      Jet* out = residual + ranges.size() + k;
      const int j = shared_range(k);
      const double* q = own;
      if (j >= 0)
        q = nearest[j];
      else
        cones[k].nearest(xy, axes, own);
      if (cones[k].holds(q))
        *out = Jet(0.0);
      else
        cones[k].evaluate(position_xy, axes, out);
    }
    return true;
  }

  /// 0.5 * sum of squared residuals at xy: the robust cost Ceres would report.
  double cost(const Eigen::Vector2d& xy) const {
    std::vector<double> r(static_cast<std::size_t>(NumResiduals()));
    (*this)(xy.data(), r.data());
    double c = 0;
    for (double x : r) c += 0.5 * x * x;
    return c;
  }

  /// The covariance of (x, y) at xy as ceres::Covariance computes it for the range residuals with
  /// the loss (cone constraints left out): (sum rho'(r^2) g g^T)^-1, g the gradient of the
  /// normalized residual r (Ceres' loss correction for a scalar residual with rho'' <= 0).
  /// False when the information matrix is singular.
  bool covariance(const Eigen::Vector2d& xy, Eigen::Matrix2d& cov) const {
    using Jet = ceres::Jet<double, 2>;
    const Jet p[2] = {Jet(xy.x(), 0), Jet(xy.y(), 1)};
    Eigen::Matrix2d info = Eigen::Matrix2d::Zero();
    for (const EchoRangeCost& c : ranges) {
      Jet r;
      c.evaluate(p, axes, &r);
      info += loss.rho_prime(r.a * r.a) * r.v * r.v.transpose();
    }
    // As ceres::Covariance's DENSE_SVD with null_space_rank 0: refuse a near-singular matrix.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(info);
    const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(1);
    if (!(hi > 0) || !(lo > 1e-14 * hi)) return false;
    cov = info.inverse();
    return cov.allFinite();
  }
};

}  // namespace trifuse::geometry
