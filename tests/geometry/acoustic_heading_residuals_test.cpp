// The TinySolver problem of one heading hypothesis (HeadingResiduals): its AutoDiff Jacobian
// against central differences, its robustified cost against Ceres' robust cost of the same
// residual blocks, its minimum against ceres::Solve, and its closed-form covariance against
// ceres::Covariance (the reference).
#include <gtest/gtest.h>

#include <ceres/covariance.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>

#include <cmath>

#include "geometry/acoustic_heading_residuals.hpp"

namespace trifuse::geometry {
namespace {

const Eigen::Vector3d kRangers[4] = {{0.91, 0.5, 0.18}, {0.97, 0.5, 0.18}, {1.03, 0.5, 0.18}, {1.09, 0.5, 0.18}};

// Three echoes of a leader at `truth` (heading `heading`), one of them off by `outlier_m`, and a
// cone constraint per ranger.
HeadingResiduals problem(const Eigen::Vector2d& truth, double heading, double outlier_m, AcousticLoss loss) {
  HeadingResiduals h;
  h.loss = RobustLoss{loss, 3.0};
  h.axes = HeadingAxes(heading);
  const double noise[4] = {0.002, -0.003, 0.001, 0.0};
  for (int i = 0; i < 3; ++i) {
    EchoRangeCost c;
    c.part = i == 2 ? HullPart::kThrusterPort : HullPart::kHull;
    c.ranger_world_m = kRangers[i];
    c.target_z_m = 0.25;
    c.heading_rad = heading;
    c.corrected_range_m = hull_part_range(c.hull, c.part, c.ranger_world_m, truth.x(), truth.y(), 0.25, heading) + noise[i] +
                          (i == 1 ? outlier_m : 0.0);
    c.sigma_m = 0.004;
    h.ranges.push_back(c);
  }
  for (int i = 0; i < 4; ++i) {
    BeamConeCost c;
    c.ranger_world_m = kRangers[i];
    c.axis_world = Eigen::Vector3d(std::sin((i - 1.5) * 0.17), std::cos((i - 1.5) * 0.17), 0).normalized();
    c.target_z_m = 0.25;
    c.heading_rad = heading;
    c.set_edge(0.25);
    c.inside = i < 3;
    h.cones.push_back(c);
  }
  return h;
}

using Function = ceres::TinySolverAutoDiffFunction<HeadingResiduals, Eigen::Dynamic, 2>;

TEST(HeadingResiduals, JacobianMatchesCentralDifferences) {
  for (AcousticLoss loss : {AcousticLoss::kCauchy, AcousticLoss::kHuber, AcousticLoss::kNone})
    for (double heading : {0.0, 0.6, -0.7}) {
      const HeadingResiduals h = problem({1.02, 1.4}, heading, 0.05, loss);
      const Function f(h);
      for (const Eigen::Vector2d& xy : {Eigen::Vector2d(1.0, 1.38), Eigen::Vector2d(1.1, 1.45), Eigen::Vector2d(0.8, 1.2)}) {
        Eigen::VectorXd r(h.NumResiduals()), rp(h.NumResiduals()), rm(h.NumResiduals());
        Eigen::MatrixXd J(h.NumResiduals(), 2);
        ASSERT_TRUE(f(xy.data(), r.data(), J.data()));
        for (int k = 0; k < 2; ++k) {
          const double step = 1e-7;
          Eigen::Vector2d p = xy, m = xy;
          p[k] += step;
          m[k] -= step;
          f(p.data(), rp.data(), nullptr);
          f(m.data(), rm.data(), nullptr);
          const Eigen::VectorXd numeric = (rp - rm) / (2 * step);
          for (int i = 0; i < h.NumResiduals(); ++i) {
            // The cone hinges have a kink at the edge: compare only away from it.
            if (i >= static_cast<int>(h.ranges.size()) && (rp[i] == 0.0) != (rm[i] == 0.0)) continue;
            EXPECT_NEAR(J(i, k), numeric[i], 1e-4 * std::max(1.0, numeric.cwiseAbs().maxCoeff()))
                << "residual " << i << " parameter " << k << " at " << xy.transpose();
          }
        }
      }
    }
}

// A cone of the same ranger and part as a range residual reuses that residual's nearest point
// (cone_range): the residuals and the Jacobian are those of the cone computing its own, exactly,
// inside the cone and beyond its edge.
TEST(HeadingResiduals, ConesSharingTheRangesNearestPointGiveTheSameValuesAndJacobian) {
  for (double heading : {0.0, 0.6, -0.7}) {
    HeadingResiduals own = problem({1.02, 1.4}, heading, 0.05, AcousticLoss::kCauchy);
    for (std::size_t i = 0; i < own.ranges.size(); ++i) own.cones[i].part = own.ranges[i].part;
    HeadingResiduals shared = own;
    shared.cone_range = {0, 1, 2, -1};
    int beyond = 0;
    for (const Eigen::Vector2d& xy : {Eigen::Vector2d(1.0, 1.38), Eigen::Vector2d(1.4, 1.1), Eigen::Vector2d(0.5, 0.9)}) {
      Eigen::VectorXd r0(own.NumResiduals()), r1(own.NumResiduals());
      Eigen::MatrixXd J0(own.NumResiduals(), 2), J1(own.NumResiduals(), 2);
      ASSERT_TRUE(Function(own)(xy.data(), r0.data(), J0.data()));
      ASSERT_TRUE(Function(shared)(xy.data(), r1.data(), J1.data()));
      EXPECT_EQ(r0, r1) << "at " << xy.transpose();
      EXPECT_EQ(J0, J1) << "at " << xy.transpose();
      for (std::size_t k = 0; k < 3; ++k) beyond += r0[static_cast<Eigen::Index>(own.ranges.size() + k)] > 0 ? 1 : 0;
    }
    EXPECT_GT(beyond, 0) << "no shared cone was tested beyond its edge";
  }
}

// The Jacobian pass TinySolver uses (the Jet overload: range gradients in closed form, cones in
// Jets only beyond their edge) against the generic template evaluated with Jets: the same values
// and derivatives to rounding, for every loss, part and heading, inside and beyond the cones.
TEST(HeadingResiduals, TheClosedFormJacobianPassEqualsAutoDiff) {
  using Jet = ceres::Jet<double, 2>;
  int beyond = 0;
  for (AcousticLoss loss : {AcousticLoss::kCauchy, AcousticLoss::kHuber, AcousticLoss::kNone})
    for (double heading : {0.0, 0.6, -0.7}) {
      HeadingResiduals h = problem({1.02, 1.4}, heading, 0.05, loss);
      for (std::size_t i = 0; i < h.ranges.size(); ++i) h.cones[i].part = h.ranges[i].part;
      for (const std::vector<int>& share : {std::vector<int>{}, std::vector<int>{0, 1, 2, -1}}) {
        h.cone_range = share;
        for (const Eigen::Vector2d& xy : {Eigen::Vector2d(1.0, 1.38), Eigen::Vector2d(1.4, 1.1), Eigen::Vector2d(0.5, 0.9),
                                          Eigen::Vector2d(0.93, 0.55)}) {
          const Jet p[2] = {Jet(xy.x(), 0), Jet(xy.y(), 1)};
          std::vector<Jet> closed(static_cast<std::size_t>(h.NumResiduals())), autodiff(closed.size());
          ASSERT_TRUE(h(p, closed.data()));
          ASSERT_TRUE(h.operator()<Jet>(p, autodiff.data()));
          for (std::size_t i = 0; i < closed.size(); ++i) {
            const double scale = std::max(1.0, autodiff[i].v.cwiseAbs().maxCoeff());
            EXPECT_NEAR(closed[i].a, autodiff[i].a, 1e-12 * std::max(1.0, std::abs(autodiff[i].a))) << i << " at " << xy.transpose();
            EXPECT_NEAR(closed[i].v[0], autodiff[i].v[0], 1e-9 * scale) << i << " at " << xy.transpose();
            EXPECT_NEAR(closed[i].v[1], autodiff[i].v[1], 1e-9 * scale) << i << " at " << xy.transpose();
            beyond += i >= h.ranges.size() && autodiff[i].a > 0 ? 1 : 0;
          }
        }
      }
    }
  EXPECT_GT(beyond, 0) << "no cone was tested beyond its edge";
}

// The same range residual blocks and loss as a ceres::Problem.
void as_ceres_problem(const HeadingResiduals& h, double* xy, ceres::LossFunction* loss, ceres::Problem& p) {
  for (const EchoRangeCost& c : h.ranges) p.AddResidualBlock(EchoRangeCost::create(c), loss, xy);
}

std::unique_ptr<ceres::LossFunction> ceres_loss(const RobustLoss& l) {
  if (l.kind == AcousticLoss::kCauchy) return std::make_unique<ceres::CauchyLoss>(l.scale);
  if (l.kind == AcousticLoss::kHuber) return std::make_unique<ceres::HuberLoss>(l.scale);
  return nullptr;
}

TEST(HeadingResiduals, RobustCostAndMinimumMatchCeres) {
  for (AcousticLoss kind : {AcousticLoss::kCauchy, AcousticLoss::kHuber}) {
    HeadingResiduals h = problem({1.02, 1.4}, 0.0, 0.04, kind);
    h.cones.clear();  // ceres::Solve gets the range terms only
    auto loss = ceres_loss(h.loss);
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem p(po);
    double xy[2] = {1.0, 1.35};
    as_ceres_problem(h, xy, loss.get(), p);
    double ceres_cost = 0;
    p.Evaluate(ceres::Problem::EvaluateOptions(), &ceres_cost, nullptr, nullptr, nullptr);
    EXPECT_NEAR(h.cost(Eigen::Vector2d(1.0, 1.35)), ceres_cost, 1e-9 * std::max(1.0, ceres_cost));

    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.logging_type = ceres::SILENT;
    so.function_tolerance = 1e-12;
    so.parameter_tolerance = 1e-12;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &p, &summary);
    const Function f(h);
    ceres::TinySolver<Function> tiny;
    Eigen::Vector2d x(1.0, 1.35);
    tiny.Solve(f, &x);
    EXPECT_NEAR(x.x(), xy[0], 1e-5);
    EXPECT_NEAR(x.y(), xy[1], 1e-5);
    EXPECT_LT((x - Eigen::Vector2d(1.02, 1.4)).norm(), 0.05);  // and it is near the truth
  }
}

TEST(HeadingResiduals, ClosedFormCovarianceEqualsCeresCovariance) {
  for (AcousticLoss kind : {AcousticLoss::kCauchy, AcousticLoss::kHuber, AcousticLoss::kNone})
    for (double outlier : {0.0, 0.03}) {
      const HeadingResiduals h = problem({1.05, 2.1}, 0.4, outlier, kind);
      const Eigen::Vector2d at(1.04, 2.11);
      Eigen::Matrix2d closed;
      ASSERT_TRUE(h.covariance(at, closed));
      auto loss = ceres_loss(h.loss);
      ceres::Problem::Options po;
      po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      ceres::Problem p(po);
      double xy[2] = {at.x(), at.y()};
      as_ceres_problem(h, xy, loss.get(), p);
      ceres::Covariance::Options co;
      co.algorithm_type = ceres::DENSE_SVD;
      co.null_space_rank = 0;
      ceres::Covariance cov(co);
      std::vector<std::pair<const double*, const double*>> blocks{{xy, xy}};
      ASSERT_TRUE(cov.Compute(blocks, &p));
      double c[4];
      ASSERT_TRUE(cov.GetCovarianceBlock(xy, xy, c));
      const Eigen::Matrix2d reference = Eigen::Map<Eigen::Matrix<double, 2, 2, Eigen::RowMajor>>(c);
      EXPECT_LT((closed - reference).norm(), 1e-9 * reference.norm()) << closed << "\nvs\n" << reference;
    }
}

TEST(HeadingResiduals, OneEchoGivesNoCovariance) {
  HeadingResiduals h = problem({1.05, 2.1}, 0.0, 0.0, AcousticLoss::kCauchy);
  h.ranges.resize(1);
  Eigen::Matrix2d c;
  EXPECT_FALSE(h.covariance({1.05, 2.1}, c));
}

}  // namespace
}  // namespace trifuse::geometry
