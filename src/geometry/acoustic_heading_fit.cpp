#include "acoustic_heading_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>

#include "acoustic_heading_residuals.hpp"

namespace trifuse::geometry {

namespace {

// The residuals of one heading hypothesis with its current association: the associated echoes'
// ranges, each associated part inside its beam's cone, the body outside the cones of the beams
// that heard only the background.
// With `inner` (a ranger), that ranger's part must come inside the cone's nominal edge, not
// only within the margin beyond it: a part pulled in from beside the cone then ends inside the
// association's edge, not on it.
HeadingResiduals build_residuals(const AcousticEchoModel& model, const HeadingFit& fit,
                                 const std::vector<EchoClass>* classes, int inner = -1) {
  const auto& o = model.options();
  HeadingResiduals h;
  h.loss = RobustLoss{o.loss, o.loss_scale_sigma};
  h.axes = model.axes(fit.heading_rad);
  for (std::size_t i = 0; i < fit.association.size(); ++i) {
    if (!fit.association[i]) continue;
    EchoRangeCost c;
    c.hull = o.hull;
    c.part = fit.association[i]->part;
    c.ranger_world_m = model.beams()[i].origin_world_m;
    c.target_z_m = model.target_z_m();
    c.heading_rad = fit.heading_rad;
    c.corrected_range_m = fit.association[i]->corrected_range_m;
    c.sigma_m = fit.association[i]->sigma_m;
    h.ranges.push_back(c);
  }
  if (classes == nullptr) return h;
  const double margin = o.cone_margin_deg * M_PI / 180.0;
  int range_index = 0;  // the range residual of beam i, when it has one (the order above)
  for (std::size_t i = 0; i < classes->size(); ++i) {
    const AcousticBeam& b = model.beams()[i];
    BeamConeCost c;
    c.hull = o.hull;
    c.ranger_world_m = b.origin_world_m;
    c.axis_world = b.axis_world;
    c.target_z_m = model.target_z_m();
    c.heading_rad = fit.heading_rad;
    if (fit.association[i]) {
      c.part = fit.association[i]->part;
      c.set_edge(b.half_angle_rad + (static_cast<int>(i) == inner ? 0.0 : margin));
      c.inside = true;
      h.cones.push_back(c);
      h.cone_range.push_back(range_index++);
    } else if ((*classes)[i] == EchoClass::kBackground) {
      c.set_edge(b.half_angle_rad - margin);
      c.inside = false;
      for (HullPart p : model.audible_parts()) {
        c.part = p;
        h.cones.push_back(c);
        h.cone_range.push_back(-1);
      }
    }
  }
  return h;
}

bool same_association(const std::vector<std::optional<EchoAssociation>>& a,
                      const std::vector<std::optional<EchoAssociation>>& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].has_value() != b[i].has_value()) return false;
    if (a[i] && a[i]->part != b[i]->part) return false;
  }
  return true;
}

int count_associated(const std::vector<std::optional<EchoAssociation>>& a) {
  int n = 0;
  for (const auto& x : a) n += x.has_value() ? 1 : 0;
  return n;
}

// The intersection of the horizontal circles of radius ri about ci and rj about cj on the side
// `fwd` points to, if they meet.
std::optional<Eigen::Vector2d> circle_intersection(const Eigen::Vector2d& ci, const Eigen::Vector2d& cj, double ri,
                                                   double rj, const Eigen::Vector2d& fwd) {
  const double d = (cj - ci).norm();
  if (d < 1e-6) return std::nullopt;
  const double a = (ri * ri - rj * rj + d * d) / (2 * d);
  const double h2 = ri * ri - a * a;
  if (h2 <= 0) return std::nullopt;
  const Eigen::Vector2d e = (cj - ci) / d, n(-e.y(), e.x());
  const Eigen::Vector2d m = ci + a * e;
  const double h = std::sqrt(h2);
  return n.dot(fwd) >= 0 ? Eigen::Vector2d(m + h * n) : Eigen::Vector2d(m - h * n);
}

// The forward intersection of the horizontal circles of radius ri about ranger i and rj about
// ranger j (the side the two beams look to), if they meet.
std::optional<Eigen::Vector2d> forward_intersection(const AcousticBeam& bi, const AcousticBeam& bj, double ri,
                                                    double rj) {
  return circle_intersection(bi.origin_world_m.head<2>(), bj.origin_world_m.head<2>(), ri, rj,
                             (bi.axis_world + bj.axis_world).head<2>());
}

}  // namespace

Eigen::Vector2d SeedPositions::behind_post(const LeaderHullOptions& hull, HullPart post, const Eigen::Vector2d& axis_xy,
                                           const HeadingAxes& axes) {
  // The post's axis is at (post_along_m, its lateral offset) in the leader frame (hull_part_range).
  return axis_xy - hull.post_along_m * Eigen::Vector2d(axes.fx, axes.fy) -
         post_lateral_offset_m(hull, post) * Eigen::Vector2d(axes.lx, axes.ly);
}

// Starting points: a sweep over bearing at the median horizontal range (from the middle of the
// hearing rangers, across the union of their cones: the range is well determined, the bearing is
// not), and the forward intersection of every pair of range circles (horizontal ranges, a typical
// echo offset added), and with post_seeds the same for a frame post's axis.
SeedPositions seed_positions(const AcousticEchoModel& model, const Eigen::VectorXd& ranges,
                             const std::vector<EchoClass>& classes) {
  SeedPositions out;
  std::vector<std::size_t> cand;
  std::vector<double> rh(classes.size(), 0.0);
  const double offset = 0.25 * model.options().hull.hull_diameter_m;
  for (std::size_t i = 0; i < classes.size(); ++i) {
    if (classes[i] != EchoClass::kCandidate) continue;
    const AcousticBeam& b = model.beams()[i];
    const double dz = b.origin_world_m.z() - model.target_z_m();
    const double r = ranges[static_cast<Eigen::Index>(i)] + offset;
    rh[i] = std::sqrt(std::max(1e-4, r * r - dz * dz));
    cand.push_back(i);
  }
  if (cand.empty()) return out;
  std::vector<double> r_sorted;
  out.lo_rad = 1e9;
  out.hi_rad = -1e9;
  for (std::size_t i : cand) {
    const AcousticBeam& b = model.beams()[i];
    out.centre += b.origin_world_m.head<2>() / static_cast<double>(cand.size());
    r_sorted.push_back(rh[i]);
    const double yaw = std::atan2(b.axis_world.x(), b.axis_world.y());
    out.lo_rad = std::min(out.lo_rad, yaw - b.half_angle_rad);
    out.hi_rad = std::max(out.hi_rad, yaw + b.half_angle_rad);
  }
  std::sort(r_sorted.begin(), r_sorted.end());
  out.radius_m = r_sorted[r_sorted.size() / 2];
  const auto& o = model.options();
  const bool posts = o.hull.model_posts && o.post_seeds;
  const double post_radius = 0.5 * o.hull.post_diameter_m;
  for (std::size_t i : cand)
    out.circles.push_back({i, rh[i], ranges[static_cast<Eigen::Index>(i)] + post_radius});
  for (std::size_t p = 0; p < cand.size(); ++p)
    for (std::size_t q = p + 1; q < cand.size(); ++q) {
      const auto& bi = model.beams()[cand[p]];
      const auto& bj = model.beams()[cand[q]];
      if (auto x = forward_intersection(bi, bj, rh[cand[p]], rh[cand[q]])) out.points.push_back(*x);
      if (!posts) continue;
      // A post spans the water column: its nearest point is at the ranger's depth, the range horizontal.
      const auto ri = ranges[static_cast<Eigen::Index>(cand[p])] + post_radius;
      const auto rj = ranges[static_cast<Eigen::Index>(cand[q])] + post_radius;
      if (auto x = forward_intersection(bi, bj, ri, rj)) out.post_points.push_back(*x);
    }
  return out;
}

Eigen::Vector2d SeedPositions::at(double a_rad) const {
  return centre + radius_m * Eigen::Vector2d(std::sin(a_rad), std::cos(a_rad));
}

double robust_rho(const AcousticTrilaterationOptions& o, double s) { return RobustLoss{o.loss, o.loss_scale_sigma}.rho(s); }

double score_pose(const AcousticEchoModel& model, const AcousticCalibration& cal, const Eigen::VectorXd& ranges,
                  const std::vector<EchoClass>& classes, const Eigen::Vector2d& xy, double heading,
                  std::vector<std::optional<EchoAssociation>>* association, int* violations, int min_echoes) {
  const auto& o = model.options();
  double score = 0.0;
  int v = 0;
  if (association) association->assign(classes.size(), std::nullopt);
  const HeadingAxes axes = model.axes(heading);
  // Candidates not yet associated; the pose is discarded once fewer than min_echoes can be.
  int open = static_cast<int>(std::count(classes.begin(), classes.end(), EchoClass::kCandidate)), matched = 0;
  for (std::size_t i = 0; i < classes.size(); ++i) {
    const int ri = static_cast<int>(i);
    if (classes[i] == EchoClass::kCandidate) {
      --open;
      const auto a = model.associate(ri, ranges[ri], xy, heading, axes, cal, o.association_gate_m);
      if (a) {
        const double res = (a->corrected_range_m - a->model_range_m) / a->sigma_m;
        score += 0.5 * robust_rho(o, res * res);
        ++matched;
        if (association) (*association)[i] = a;
      } else {
        score += o.outlier_cost;
        if (matched + open < min_echoes) return std::numeric_limits<double>::infinity();
      }
    } else if (classes[i] == EchoClass::kBackground && model.audible_part_inside_cone(ri, xy, axes)) {
      score += o.outlier_cost;
      ++v;
    }
  }
  if (violations) *violations = v;
  return score;
}

bool heading_fit_covariance(const AcousticEchoModel& model, HeadingFit& fit) {
  const HeadingResiduals h = build_residuals(model, fit, nullptr);
  Eigen::Matrix2d c;
  fit.has_covariance = h.covariance(fit.xy, c) && c.determinant() > 0;
  if (fit.has_covariance) fit.covariance_m2 = c;
  return fit.has_covariance;
}

HeadingResiduals heading_fit_residuals(const AcousticEchoModel& model, const HeadingFit& fit,
                                       const std::vector<EchoClass>* classes) {
  return build_residuals(model, fit, classes);
}

namespace {

// Local refinement from one start: solve, re-associate, until the association is stable. Each
// solve is one small dense Levenberg-Marquardt problem (ceres::TinySolver, AutoDiff), kept inside
// the pool.
// With `held` (a ranger), refinement stops once that ranger's echo leaves the part `fit` gives it;
// with `pull_in` as well, that part is drawn inside the cone's nominal edge (build_residuals).
HeadingFit refine(const AcousticEchoModel& model, const AcousticCalibration& cal, const Eigen::VectorXd& ranges,
                  const std::vector<EchoClass>& classes, HeadingFit fit, int held = -1, bool pull_in = false) {
  const auto& o = model.options();
  const auto& pool = o.environment_map.pool;
  HeadingFit best = fit;  // the start itself competes
  best.target_echoes = count_associated(fit.association);
  best.solved = best.target_echoes >= 2;
  if (!best.solved) best.score = std::numeric_limits<double>::infinity();
  for (int round = 0; round < 4; ++round) {
    using Function = ceres::TinySolverAutoDiffFunction<HeadingResiduals, Eigen::Dynamic, 2>;
    const HeadingResiduals residuals = build_residuals(model, fit, &classes, pull_in ? held : -1);
    Function f(residuals);
    ceres::TinySolver<Function> solver;
    solver.options.max_num_iterations = o.max_iterations;
    solver.options.function_tolerance = o.function_tolerance;
    solver.options.initial_trust_region_radius = o.initial_trust_region_radius;
    Eigen::Vector2d xy = fit.xy;
    solver.Solve(f, &xy);
    if (!xy.allFinite()) break;
    xy.x() = std::clamp(xy.x(), 0.0, pool.size_x_m);
    xy.y() = std::clamp(xy.y(), 0.0, pool.size_y_m);
    fit.xy = xy;
    std::vector<std::optional<EchoAssociation>> a;
    fit.score = score_pose(model, cal, ranges, classes, fit.xy, fit.heading_rad, &a, &fit.cone_violations);
    if (count_associated(a) < 2) break;
    if (held >= 0) {
      const auto& h = a[static_cast<std::size_t>(held)];
      if (!h || h->part != fit.association[static_cast<std::size_t>(held)]->part) break;
    }
    const bool stable = same_association(a, fit.association);
    fit.association = a;
    fit.target_echoes = count_associated(a);
    fit.solved = true;
    if (fit.score < best.score) best = fit;
    if (stable) break;
  }
  return best;
}

}  // namespace

namespace {

// A seed scored for one heading, after one radial step: moved by the mean residual of its
// echoes, toward or away from them, when that scores better. Empty when fewer than 2 echoes fit.
std::optional<HeadingFit> scored_seed(const AcousticEchoModel& model, const AcousticCalibration& cal,
                                      const Eigen::VectorXd& ranges, const std::vector<EchoClass>& classes,
                                      double heading, const Eigen::Vector2d& s) {
  HeadingFit f;
  f.heading_rad = heading;
  f.xy = s;
  f.score = score_pose(model, cal, ranges, classes, s, heading, &f.association, nullptr, 2);
  const int n = count_associated(f.association);
  if (n < 2) return std::nullopt;
  double mean = 0.0;
  Eigen::Vector2d away = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < f.association.size(); ++i) {
    if (!f.association[i]) continue;
    mean += (f.association[i]->corrected_range_m - f.association[i]->model_range_m) / n;
    away += (s - model.beams()[i].origin_world_m.head<2>()).normalized();
  }
  // The stepped pose's association goes to a reused buffer (no allocation per seed); swapped in
  // when the step wins, the seed's own buffer is reused next.
  thread_local std::vector<std::optional<EchoAssociation>> stepped;
  const Eigen::Vector2d t = s + mean * away.normalized();
  const double score = score_pose(model, cal, ranges, classes, t, heading, &stepped, nullptr, 2);
  if (count_associated(stepped) >= 2 && score < f.score) {
    f.xy = t;
    f.score = score;
    f.association.swap(stepped);
  }
  return f;
}

// True when `fit` explains every candidate echo, three or more, at a score below `skip` (> 0):
// the pose is pinned. Two range circles always meet where they meet: two echoes explained are
// no evidence that the pose is the right one.
bool pins_the_pose(const std::vector<EchoClass>& classes, const HeadingFit& fit, double skip) {
  if (!(skip > 0) || !(fit.score < skip)) return false;
  const auto candidates = std::count(classes.begin(), classes.end(), EchoClass::kCandidate);
  return candidates >= 3 && count_associated(fit.association) == candidates;
}

// True when a scored pairwise seed pins the pose below the options' sweep_skip_score: the
// sweep, which looks for the bearing the circles leave open, is not needed.
bool pairs_pin_the_pose(const AcousticEchoModel& model, const std::vector<EchoClass>& classes,
                        const std::vector<std::pair<double, HeadingFit>>& pairs) {
  const double skip = model.options().sweep_skip_score;
  return std::any_of(pairs.begin(), pairs.end(),
                     [&](const auto& p) { return pins_the_pose(classes, p.second, skip); });
}

// The reference point of a leader at `heading` whose post's axis lies on circle `post_m` about
// ranger j and whose hull's nearest surface lies `range_m` from ranger i: on i's circle and on
// j's post circle moved back by the post's offset at this heading. The hull's circle starts with
// the seeds' typical echo offset and is corrected twice by what the hull's nearest surface at
// the intersection leaves of the echo. Empty when the circles do not meet.
std::optional<Eigen::Vector2d> body_post_point(const AcousticEchoModel& model, std::size_t i, std::size_t j,
                                               double body_m, double range_m, double post_m, HullPart post,
                                               double heading, const HeadingAxes& axes) {
  const AcousticBeam& bi = model.beams()[i];
  const AcousticBeam& bj = model.beams()[j];
  const Eigen::Vector2d ci = bi.origin_world_m.head<2>(), fwd = (bi.axis_world + bj.axis_world).head<2>();
  const Eigen::Vector2d cj = SeedPositions::behind_post(model.options().hull, post, bj.origin_world_m.head<2>(), axes);
  auto x = circle_intersection(ci, cj, body_m, post_m, fwd);
  for (int pass = 0; pass < 2 && x; ++pass) {
    const double hull_m = model.part_range_m(static_cast<int>(i), HullPart::kHull, *x, heading);
    x = circle_intersection(ci, cj, (*x - ci).norm() + range_m - hull_m, post_m, fwd);
  }
  return x;
}

// The mixed body-post seeds of one heading (mixed_post_seeds): for every ordered pair of
// hearing beams (i the body's, j a post's) and either post, the body_post_point, kept when the
// post lies inside beam j's cone there.
std::vector<Eigen::Vector2d> mixed_post_points(const AcousticEchoModel& model, const AcousticCalibration& cal,
                                               const Eigen::VectorXd& ranges, double heading, const SeedPositions& seeds) {
  std::vector<Eigen::Vector2d> out;
  const HeadingAxes axes = model.axes(heading);
  for (const auto& ci : seeds.circles)
    for (const auto& cj : seeds.circles) {
      if (ci.beam == cj.beam) continue;
      const AcousticBeam& bj = model.beams()[cj.beam];
      for (HullPart post : {HullPart::kPostPort, HullPart::kPostStarboard}) {
        const auto x = body_post_point(model, ci.beam, cj.beam, ci.body_m, ranges[static_cast<Eigen::Index>(ci.beam)],
                                       cj.post_m - cal.post_bias_m, post, heading, axes);
        if (!x) continue;
        double q[3];
        hull_part_range(model.options().hull, post, bj.origin_world_m, x->x(), x->y(), model.target_z_m(), axes, q);
        if (cos_off_axis_exceeds(bj.origin_world_m, bj.axis_world, Eigen::Vector3d(q[0], q[1], q[2]), bj.cos_outer_edge))
          out.push_back(*x);
      }
    }
  return out;
}

// The seeds of one heading, scored: the pairwise points first, and when they do not pin the
// pose (pairs_pin_the_pose), the sweep at the coarse step, then at the fine step within one
// coarse step of the best few coarse bearings, ranked ahead of the pairwise points, and after
// them the body-post points.
std::vector<std::pair<double, HeadingFit>> ranked_seeds(const AcousticEchoModel& model, const AcousticCalibration& cal,
                                                        const Eigen::VectorXd& ranges,
                                                        const std::vector<EchoClass>& classes, double heading,
                                                        const SeedPositions& seeds) {
  const auto& o = model.options();
  const double fine = o.seed_step_deg * M_PI / 180.0;
  const double coarse = std::max(fine, o.seed_coarse_step_deg * M_PI / 180.0);
  std::vector<std::pair<double, HeadingFit>> pairs, ranked;
  for (const auto& p : seeds.points)
    if (auto f = scored_seed(model, cal, ranges, classes, heading, p)) pairs.emplace_back(f->score, std::move(*f));
  const HeadingAxes axes = model.axes(heading);
  for (const Eigen::Vector2d& axis_xy : seeds.post_points)
    for (HullPart post : {HullPart::kPostPort, HullPart::kPostStarboard}) {
      const Eigen::Vector2d s = SeedPositions::behind_post(o.hull, post, axis_xy, axes);
      if (auto f = scored_seed(model, cal, ranges, classes, heading, s)) pairs.emplace_back(f->score, std::move(*f));
    }
  if (pairs_pin_the_pose(model, classes, pairs)) return pairs;
  auto add = [&](const Eigen::Vector2d& s) {
    if (auto f = scored_seed(model, cal, ranges, classes, heading, s)) ranked.emplace_back(f->score, std::move(*f));
  };
  if (seeds.radius_m > 0) {
    std::vector<std::pair<double, double>> sweep;  // (score, bearing)
    for (double a = seeds.lo_rad; a <= seeds.hi_rad + 1e-9; a += coarse) {
      const std::size_t before = ranked.size();
      add(seeds.at(a));
      if (ranked.size() > before) sweep.emplace_back(ranked.back().first, a);
    }
    if (coarse > fine) {
      std::sort(sweep.begin(), sweep.end());
      const std::size_t best = std::min(sweep.size(), static_cast<std::size_t>(std::max(1, o.starts)));
      for (std::size_t k = 0; k < best; ++k)
        for (double d = fine; d < coarse - 1e-9; d += fine)
          for (double a : {sweep[k].second - d, sweep[k].second + d})
            if (a >= seeds.lo_rad - 1e-9 && a <= seeds.hi_rad + 1e-9) add(seeds.at(a));
    }
  }
  for (auto& p : pairs) ranked.push_back(std::move(p));
  // The body-post seeds only where a third echo can confirm one: two range circles always meet
  // somewhere, and two echoes read as body and post give an exact, wrong pose as readily as a
  // right one (a leader beside the head with one beam on it was read 28 cm off).
  if (o.hull.model_posts && o.mixed_post_seeds && seeds.circles.size() >= 3)
    for (const Eigen::Vector2d& x : mixed_post_points(model, cal, ranges, heading, seeds))
      if (auto f = scored_seed(model, cal, ranges, classes, heading, x)) ranked.emplace_back(f->score, std::move(*f));
  return ranked;
}

}  // namespace

RankedSeeds rank_seeds(const AcousticEchoModel& model, const AcousticCalibration& cal, const Eigen::VectorXd& ranges,
                       const std::vector<EchoClass>& classes, double heading, const SeedPositions& seeds) {
  RankedSeeds r;
  r.heading_rad = heading;
  r.seeds = ranked_seeds(model, cal, ranges, classes, heading, seeds);
  // Order indices, not the fits (each carries a vector): the ties keep the order of the seeds.
  r.order.resize(r.seeds.size());
  for (std::size_t k = 0; k < r.order.size(); ++k) r.order[k] = k;
  std::stable_sort(r.order.begin(), r.order.end(),
                   [&](std::size_t a, std::size_t b) { return r.seeds[a].first < r.seeds[b].first; });
  return r;
}

double RankedSeeds::best_score() const {
  return order.empty() ? std::numeric_limits<double>::infinity() : seeds[order.front()].first;
}

HeadingFit refine_seeds(const AcousticEchoModel& model, const AcousticCalibration& cal, const Eigen::VectorXd& ranges,
                        const std::vector<EchoClass>& classes, const RankedSeeds& ranked, bool covariance) {
  // Refine the best few distinct seeds and keep the best result; stop once it pins the pose
  // (start_skip_score).
  const double skip = model.options().start_skip_score;
  HeadingFit best;
  best.heading_rad = ranked.heading_rad;
  best.score = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector2d> tried;
  const auto starts = static_cast<std::size_t>(model.options().starts);
  for (std::size_t k : ranked.order) {
    const HeadingFit& start = ranked.seeds[k].second;
    if (tried.size() >= starts) break;
    bool near = false;
    const double sep = std::max(0.02, 0.04 * (start.xy - model.beams().front().origin_world_m.head<2>()).norm());
    for (const auto& t : tried) near = near || (t - start.xy).norm() < sep;
    if (near) continue;
    tried.push_back(start.xy);
    HeadingFit f = refine(model, cal, ranges, classes, start);
    if (f.solved && f.score < best.score) best = std::move(f);
    if (best.solved && pins_the_pose(classes, best, skip)) break;
  }
  best.refined_starts = static_cast<int>(tried.size());
  if (best.solved && covariance) heading_fit_covariance(model, best);
  return best;
}

std::vector<HeadingFit> association_alternatives(const AcousticEchoModel& model, const AcousticCalibration& cal,
                                                 const Eigen::VectorXd& ranges, const std::vector<EchoClass>& classes,
                                                 const HeadingFit& fit) {
  std::vector<HeadingFit> out;
  const AssociationAlternatives which = model.options().association_alternatives;
  if (!fit.solved || which == AssociationAlternatives::kNone) return out;
  const double gate = model.options().association_gate_m;
  const double slack = model.options().alternative_cone_slack_deg * M_PI / 180.0;
  for (std::size_t i = 0; i < fit.association.size(); ++i) {
    const int ri = static_cast<int>(i);
    // An echo left unexplained because the part that explains its range lies just beside the
    // cone: the pose with the echo off that part, the cone constraint pulling the part in.
    const bool beside = !fit.association[i] && classes[i] == EchoClass::kCandidate && slack > 0;
    if (!fit.association[i] && !beside) continue;
    for (const EchoAssociation& a :
         model.associations(ri, ranges[ri], fit.xy, fit.heading_rad, cal, gate, beside ? slack : 0.0)) {
      if (!beside && a.part == fit.association[i]->part) continue;
      if (!beside && which == AssociationAlternatives::kBody &&
          !(is_body_part(a.part) && is_body_part(fit.association[i]->part)))
        continue;
      HeadingFit start = fit;
      start.association[i] = a;
      start.score = std::numeric_limits<double>::infinity();  // the start does not compete: its pose is fit's
      HeadingFit f = refine(model, cal, ranges, classes, start, ri, beside);
      // A distinct optimum: solved, the echo still off the other part, a pose of its own.
      if (!f.solved || !std::isfinite(f.score) || !f.association[i] || f.association[i]->part != a.part) continue;
      bool seen = (f.xy - fit.xy).norm() < 1e-3;
      for (const HeadingFit& g : out) seen = seen || (f.xy - g.xy).norm() < 1e-3;
      if (seen) continue;
      f.refined_starts = 1;
      out.push_back(std::move(f));
    }
  }
  return out;
}

HeadingFit fit_heading(const AcousticEchoModel& model, const AcousticCalibration& cal, const Eigen::VectorXd& ranges,
                       const std::vector<EchoClass>& classes, double heading, const SeedPositions& seeds,
                       bool covariance) {
  return refine_seeds(model, cal, ranges, classes, rank_seeds(model, cal, ranges, classes, heading, seeds), covariance);
}

}  // namespace trifuse::geometry
