// One heading hypothesis of the acoustic estimator: associate the candidate echoes with the
// leader's parts, solve the robust least squares over the position in Ceres, re-associate until
// stable, and score the result (robust cost, unexplained echoes, cone violations); and the
// other optima of the same heading where an echo came off another part (association
// alternatives).
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "acoustic_echo_model.hpp"

namespace trifuse::geometry {

/// The result of one heading hypothesis.
struct HeadingFit {
  double heading_rad = 0.0;
  bool solved = false;                       ///< at least two echoes were explained and Ceres converged
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Zero();
  bool has_covariance = false;
  double score = 0.0;                        ///< negative log-likelihood: robust cost + outliers + cone violations
  int target_echoes = 0;                     ///< echoes explained by the leader
  int cone_violations = 0;                   ///< background-only beams whose cone holds the body
  int refined_starts = 0;                    ///< starting positions refine_seeds() refined to reach it
  std::vector<std::optional<EchoAssociation>> association;  ///< per ranger
};

/// Starting positions, shared by the heading hypotheses: a sweep over bearing at the median
/// horizontal range across the hearing beams' cones, and the forward intersection of every pair of
/// range circles.
struct SeedPositions {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< the sweep's centre (middle of the hearing rangers)
  double radius_m = 0.0;                             ///< the sweep's radius; 0: no sweep
  double lo_rad = 0.0, hi_rad = 0.0;                 ///< the sweep's bearings (from +y toward +x)
  std::vector<Eigen::Vector2d> points;               ///< pairwise intersections
  /// Pairwise intersections of the circles a frame post's axis lies on (range + post radius),
  /// one per pair of hearing beams: where either post would stand (world, horizontal).
  std::vector<Eigen::Vector2d> post_points;
  /// A hearing beam's two circles (horizontal radii about its ranger): the reference point's
  /// (range + a typical echo offset) and a post axis' (range + the post's radius).
  struct Circles {
    std::size_t beam = 0;
    double body_m = 0.0, post_m = 0.0;
  };
  std::vector<Circles> circles;  ///< one per hearing beam, for the mixed hull-post seeds
  /// The leader's reference point for a post at `axis_xy` under heading axes `axes`.
  static Eigen::Vector2d behind_post(const LeaderHullOptions& hull, HullPart post, const Eigen::Vector2d& axis_xy,
                                     const HeadingAxes& axes);
  /// The sweep's point at bearing `a`.
  Eigen::Vector2d at(double a_rad) const;
};
SeedPositions seed_positions(const AcousticEchoModel& model, const Eigen::VectorXd& ranges,
                             const std::vector<EchoClass>& classes);

/// Scores a pose: robust cost of the associated echoes, outlier_cost per unexplained candidate,
/// outlier_cost per background beam whose cone holds the body. Fills `association`.
/// With `min_echoes` > 0 it stops, returning infinity, as soon as fewer than that many echoes
/// could still be associated (a pose its caller would discard).
double score_pose(const AcousticEchoModel& model, const AcousticCalibration& cal, const Eigen::VectorXd& ranges,
                  const std::vector<EchoClass>& classes, const Eigen::Vector2d& xy, double heading_rad,
                  std::vector<std::optional<EchoAssociation>>* association = nullptr, int* violations = nullptr,
                  int min_echoes = 0);

/// The seeds of one heading, scored: the sweep at the options' seed_coarse_step_deg, then at
/// seed_step_deg around its best few bearings, then the pairwise points (the reference point's,
/// then the posts' placed behind them at this heading), then with three or more hearing beams
/// the body-post points (mixed_post_seeds: one beam's echo off the hull, another's off a post);
/// only the pairwise points when one of them explains every candidate echo (three or more)
/// below the options' sweep_skip_score.
struct RankedSeeds {
  double heading_rad = 0.0;
  std::vector<std::pair<double, HeadingFit>> seeds;  ///< (score, seed after its radial step)
  std::vector<std::size_t> order;                    ///< indices into seeds, best score first
  /// The best seed's score (infinity without a seed that explains 2 echoes).
  double best_score() const;
};
RankedSeeds rank_seeds(const AcousticEchoModel& model, const AcousticCalibration& cal, const Eigen::VectorXd& ranges,
                       const std::vector<EchoClass>& classes, double heading_rad, const SeedPositions& seeds);

/// Refines the options' `starts` best distinct seeds of one heading and keeps the best fit.
/// Computes the covariance (closed form) when `covariance` is true.
HeadingFit refine_seeds(const AcousticEchoModel& model, const AcousticCalibration& cal, const Eigen::VectorXd& ranges,
                        const std::vector<EchoClass>& classes, const RankedSeeds& ranked, bool covariance);

/// The other local optima of one heading that differ from `fit` in which part one echo came
/// off: for each echo that another part also explains within the gate at fit's pose, refined
/// from there with that part (then re-associated until stable, as refine_seeds() does). Kept
/// when the echo is still that part's at the result and the pose is a new one. Near the head one
/// beam may hear the hull or a thruster a few centimetres apart; the two poses are both
/// consistent with the pings, and a mixture over them says so. Also, with
/// alternative_cone_slack_deg, for each candidate echo `fit` leaves unexplained whose range a
/// part beside that beam's cone (by no more than the slack) explains: refined with the echo off
/// that part, its cone constraint drawing it inside the nominal edge.
std::vector<HeadingFit> association_alternatives(const AcousticEchoModel& model, const AcousticCalibration& cal,
                                                 const Eigen::VectorXd& ranges, const std::vector<EchoClass>& classes,
                                                 const HeadingFit& fit);

/// Fits the position for one heading from the best of `seeds`: the sweep is scored at the
/// options' seed_coarse_step_deg, then at seed_step_deg around its best few bearings. Computes
/// the covariance (closed form) when `covariance` is true.
HeadingFit fit_heading(const AcousticEchoModel& model, const AcousticCalibration& cal, const Eigen::VectorXd& ranges,
                       const std::vector<EchoClass>& classes, double heading_rad, const SeedPositions& seeds,
                       bool covariance);

/// Computes the covariance of an already solved fit (its association and position) in closed
/// form from the Jacobian at the solution, as ceres::Covariance would (a test keeps it honest).
bool heading_fit_covariance(const AcousticEchoModel& model, HeadingFit& fit);

/// The least-squares problem of a fit's association: its range residuals, and with `classes` its
/// cone constraints too.
struct HeadingResiduals;
HeadingResiduals heading_fit_residuals(const AcousticEchoModel& model, const HeadingFit& fit,
                                       const std::vector<EchoClass>* classes);

/// The robust loss rho(s) of the options, s = squared normalized residual (Ceres' convention).
double robust_rho(const AcousticTrilaterationOptions& o, double s);

}  // namespace trifuse::geometry
