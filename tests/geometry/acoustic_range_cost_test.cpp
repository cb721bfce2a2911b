// The acoustic estimator's Ceres cost functors against central numerical derivatives, and its
// hull model against a brute-force search over sampled surface points.
#include <gtest/gtest.h>

#include <ceres/numeric_diff_cost_function.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "geometry/acoustic_range_cost.hpp"
#include "geometry/leader_hull_model.hpp"

namespace trifuse::geometry {
namespace {

// Evaluates a 1-residual, 2-parameter cost function and its Jacobian at xy.
void evaluate(const ceres::CostFunction& f, const Eigen::Vector2d& xy, double& r, Eigen::Vector2d& J) {
  const double* params[1] = {xy.data()};
  double jac[2];
  double* jacs[1] = {jac};
  ASSERT_TRUE(f.Evaluate(params, &r, jacs));
  J << jac[0], jac[1];
}

template <class Functor>
void expect_matches_numeric(const Functor& functor, const Eigen::Vector2d& xy) {
  std::unique_ptr<ceres::CostFunction> autodiff(Functor::create(functor));
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-7;
  ceres::NumericDiffCostFunction<Functor, ceres::CENTRAL, 1, 2> numeric(new Functor(functor), ceres::TAKE_OWNERSHIP, 1, nd);
  double ra = 0, rn = 0;
  Eigen::Vector2d Ja, Jn;
  evaluate(*autodiff, xy, ra, Ja);
  evaluate(numeric, xy, rn, Jn);
  EXPECT_NEAR(ra, rn, 1e-9);
  EXPECT_NEAR(Ja.x(), Jn.x(), 1e-5 * std::max(1.0, Jn.norm())) << "at " << xy.transpose();
  EXPECT_NEAR(Ja.y(), Jn.y(), 1e-5 * std::max(1.0, Jn.norm())) << "at " << xy.transpose();
}

const Eigen::Vector3d kRanger(0.97, 0.5, 0.18);

TEST(EchoRangeCost, JacobianMatchesNumericalDerivativesForEveryPartAndHeading) {
  for (int part = 0; part < kHullPartCount; ++part)
    for (double heading_deg : {45.0, 0.0, -45.0, 20.0})
      for (const Eigen::Vector2d& xy : {Eigen::Vector2d(1.0, 0.7), Eigen::Vector2d(0.62, 1.93), Eigen::Vector2d(1.41, 3.1)}) {
        EchoRangeCost c;
        c.part = static_cast<HullPart>(part);
        c.ranger_world_m = kRanger;
        c.target_z_m = 0.25;
        c.heading_rad = heading_deg * M_PI / 180;
        c.corrected_range_m = 0.9 * (xy - kRanger.head<2>()).norm();
        c.sigma_m = 0.004;
        SCOPED_TRACE("part " + std::to_string(part) + " heading " + std::to_string(heading_deg));
        expect_matches_numeric(c, xy);
      }
}

TEST(BeamConeCost, JacobianMatchesNumericalDerivativesWhereTheConstraintIsActive) {
  const Eigen::Vector3d axis = Eigen::Vector3d(std::sin(-15 * M_PI / 180), std::cos(-15 * M_PI / 180), 0).normalized();
  for (bool inside : {true, false})
    for (const Eigen::Vector2d& xy : {Eigen::Vector2d(1.3, 1.2), Eigen::Vector2d(0.6, 1.2), Eigen::Vector2d(0.9, 2.5)}) {
      BeamConeCost c;
      c.part = HullPart::kHull;
      c.ranger_world_m = kRanger;
      c.axis_world = axis;
      c.target_z_m = 0.25;
      c.heading_rad = 0.3;
      c.set_edge(18 * M_PI / 180);
      c.inside = inside;
      std::unique_ptr<ceres::CostFunction> f(BeamConeCost::create(c));
      double r = 0;
      Eigen::Vector2d J;
      evaluate(*f, xy, r, J);
      EXPECT_GE(r, 0.0);
      if (r > 1e-6) expect_matches_numeric(c, xy);  // away from the kink at the cone's edge
      else EXPECT_EQ(J.norm(), 0.0);
    }
  // A leader straight ahead on the axis is inside: no cost for "inside", a cost for "outside".
  BeamConeCost c;
  c.ranger_world_m = kRanger;
  c.axis_world = Eigen::Vector3d::UnitY();
  c.target_z_m = 0.25;
  c.set_edge(0.3);
  c.inside = true;
  const Eigen::Vector2d ahead(0.97, 1.5);
  double r = 0;
  c(ahead.data(), &r);
  EXPECT_EQ(r, 0.0);
  c.inside = false;
  c(ahead.data(), &r);
  EXPECT_GT(r, 1.0);
}

// The nearest surface point of a part, found by brute force over points sampled on it.
double brute_force_range(const LeaderHullOptions& h, HullPart part, const Eigen::Vector3d& s, const Eigen::Vector3d& ref,
                         double heading) {
  const Eigen::Vector3d f(-std::sin(heading), std::cos(heading), 0), l(std::cos(heading), std::sin(heading), 0), u(0, 0, 1);
  double best = 1e9;
  double b0 = 0, a0 = h.hull_start_m, a1 = h.hull_start_m + h.hull_length_m, r = 0.5 * h.hull_diameter_m;
  if (part == HullPart::kThrusterPort || part == HullPart::kThrusterStarboard) {
    b0 = (part == HullPart::kThrusterPort ? -0.5 : 0.5) * h.thruster_spacing_m;
    a0 = 0;
    a1 = h.thruster_length_m;
    r = 0.5 * h.propeller_diameter_m;
  }
  for (int i = 0; i <= 200; ++i)      // along
    for (int j = 0; j < 360; ++j)     // around
      for (int k = 0; k <= 20; ++k) {  // radius (end caps and side)
        const double a = a0 + (a1 - a0) * i / 200.0, phi = 2 * M_PI * j / 360.0, rho = r * k / 20.0;
        if (k < 20 && i != 0 && i != 200) continue;  // interior points of the solid are never nearest
        const Eigen::Vector3d p = ref + a * f + (b0 + rho * std::cos(phi)) * l + rho * std::sin(phi) * u;
        best = std::min(best, (p - s).norm());
      }
  return best;
}

TEST(LeaderHullModel, NearestSurfaceMatchesABruteForceSearch) {
  LeaderHullOptions h;
  const Eigen::Vector3d ref(1.05, 0.9, 0.25);
  for (int part = 0; part < 3; ++part)
    for (double heading : {0.0, M_PI / 4, -M_PI / 4, 1.2}) {
      const double model = hull_part_range(h, static_cast<HullPart>(part), kRanger, ref.x(), ref.y(), ref.z(), heading);
      EXPECT_NEAR(model, brute_force_range(h, static_cast<HullPart>(part), kRanger, ref, heading), 1.5e-3)
          << "part " << part << " heading " << heading;
    }
}

TEST(LeaderHullModel, PostIsAVerticalCylinderBesideTheHull) {
  LeaderHullOptions h;
  // Heading 0: the starboard post stands at (x + lateral, y + along), its face post_diameter / 2 closer.
  const double x = 1.0, y = 1.5;
  double q[3];
  const double r = hull_part_range(h, HullPart::kPostStarboard, kRanger, x, y, 0.25, 0.0, q);
  const double expected = std::hypot(x + h.post_lateral_m - kRanger.x(), y + h.post_along_m - kRanger.y()) - 0.5 * h.post_diameter_m;
  EXPECT_NEAR(r, expected, 1e-9);
  EXPECT_NEAR(q[2], kRanger.z(), 1e-12);  // the nearest point is at the ranger's depth
}

TEST(LeaderHullModel, TheConeTestOnSquaresAgreesWithTheAngle) {
  // cos_off_axis_exceeds(c) must say angle < acos(c), for edges narrower and wider than 90 deg,
  // points in every direction (behind the ranger too) and the point at the ranger itself.
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 1.0, -0.1).normalized();
  int checked = 0;
  for (double edge_deg : {5.0, 18.0, 19.5, 60.0, 89.0, 91.0, 120.0})
    for (double az = -180.0; az < 180.0; az += 7.0)
      for (double el : {-60.0, -10.0, 0.0, 25.0}) {
        const double a = az * M_PI / 180, e = el * M_PI / 180;
        const Eigen::Vector3d v(std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e));
        const Eigen::Vector3d p = kRanger + 0.7 * v;
        const double angle = std::acos(std::clamp(axis.dot(v), -1.0, 1.0));
        const double c = std::cos(edge_deg * M_PI / 180);
        if (std::abs(angle - edge_deg * M_PI / 180) < 1e-9) continue;  // on the edge: either answer
        EXPECT_EQ(cos_off_axis_exceeds(kRanger, axis, p, c), angle < edge_deg * M_PI / 180)
            << "edge " << edge_deg << " az " << az << " el " << el;
        ++checked;
      }
  EXPECT_GT(checked, 1000);
  EXPECT_TRUE(cos_off_axis_exceeds(kRanger, axis, kRanger, std::cos(0.3)));  // at the ranger: cosine 1
}

}  // namespace
}  // namespace trifuse::geometry
