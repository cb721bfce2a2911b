#include "trifuse/geometry/acoustic_trilateration.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "acoustic_calibration.hpp"
#include "acoustic_echo_model.hpp"
#include "acoustic_heading_fit.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/core/position_mixture.hpp"
#include "trifuse/core/softmax_temperature.hpp"

namespace trifuse::geometry {

namespace {

constexpr double kDeg = M_PI / 180.0;

Direction direction_of_heading(double heading_rad) {
  if (heading_rad > 10 * kDeg) return Direction::kLeft;
  if (heading_rad < -10 * kDeg) return Direction::kRight;
  return Direction::kStraight;
}

// The posterior over the fits, the heading hypotheses' and their association alternatives'
// (uniform prior, scores over `temperature`; weights below 1e-4 dropped), and the position
// mixture's mean and covariance, before the calibrated scale.
struct HeadingMixture {
  std::vector<double> weight;  ///< per fit
  Eigen::Vector2d mean_m = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Zero();  ///< within + between
  Eigen::Matrix2d within_m2 = Eigen::Matrix2d::Zero();      ///< the fits' own covariances, weighted
  Eigen::Matrix2d between_m2 = Eigen::Matrix2d::Zero();     ///< the spread of the fits' positions
};

// Computes the covariance of each fit that carries weight; none when one is rank-deficient.
std::optional<HeadingMixture> mix_headings(const AcousticEchoModel& model, std::vector<HeadingFit>& fits,
                                           double temperature) {
  HeadingMixture m;
  std::vector<double> scores;
  for (const auto& f : fits) scores.push_back(f.score);
  m.weight = softmax_of_costs(scores, temperature);
  double wsum = 0;
  for (double& w : m.weight) wsum += (w = w < 1e-4 ? 0.0 : w);
  for (std::size_t k = 0; k < fits.size(); ++k) {
    m.weight[k] /= wsum;
    if (m.weight[k] > 0 && !heading_fit_covariance(model, fits[k])) return std::nullopt;
  }
  moment_match(fits.size(), m.weight.data(), [&](std::size_t k) { return fits[k].xy; },
               [&](std::size_t k) { return fits[k].covariance_m2; }, m.mean_m, m.covariance_m2);
  for (std::size_t k = 0; k < fits.size(); ++k)
    if (m.weight[k] > 0) m.within_m2 += m.weight[k] * fits[k].covariance_m2;
  m.between_m2 = m.covariance_m2 - m.within_m2;
  return m;
}

// The association alternatives of every fit within heading_prune_cost temperatures of the best
// fit (the others carry no posterior weight), appended to `fits`. A heading's entry in
// `heading_scores` (when given) becomes the best of its fits.
void add_association_alternatives(const AcousticEchoModel& model, const AcousticCalibration& cal,
                                  const Eigen::VectorXd& ranges, const std::vector<EchoClass>& classes,
                                  double temperature, std::vector<HeadingFit>& fits, std::vector<double>* heading_scores) {
  const auto& o = model.options();
  double best = std::numeric_limits<double>::infinity();
  for (const HeadingFit& f : fits) best = std::min(best, f.score);
  const std::size_t n = fits.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (!(fits[k].score <= best + o.heading_prune_cost * temperature)) continue;
    for (HeadingFit& a : association_alternatives(model, cal, ranges, classes, fits[k])) {
      const int h = model.heading_index(a.heading_rad);
      if (heading_scores && h >= 0) {
        double& s = (*heading_scores)[static_cast<std::size_t>(h)];
        s = std::min(s, a.score);
      }
      fits.push_back(std::move(a));
    }
  }
}

}  // namespace

std::vector<Problem> AcousticNoiseOptions::validate() const {
  Problems p;
  p.require(std::isfinite(sigma_floor_m) && sigma_floor_m > 0, "sigma_floor_m",
            "must be > 0 (got " + format_number(sigma_floor_m) + ")");
  p.require(std::isfinite(sigma_per_m) && sigma_per_m >= 0, "sigma_per_m",
            "must be >= 0 (got " + format_number(sigma_per_m) + ")");
  p.require(std::isfinite(model_error_m) && model_error_m >= 0, "model_error_m",
            "must be >= 0 (got " + format_number(model_error_m) + ")");
  return p.take();
}

std::vector<Problem> AcousticCalibration::validate() const {
  Problems p;
  auto finite = [&](const std::vector<double>& v, const std::string& key) {
    for (std::size_t i = 0; i < v.size(); ++i)
      p.require(std::isfinite(v[i]), key + "[" + std::to_string(i) + "]", "must be finite (got " + format_number(v[i]) + ")");
  };
  auto positive = [&](const std::vector<double>& v, const std::string& key) {
    p.require(!v.empty(), key, "must list one value per range band");
    for (std::size_t i = 0; i < v.size(); ++i)
      p.require(std::isfinite(v[i]) && v[i] > 0, key + "[" + std::to_string(i) + "]",
                "must be > 0 (got " + format_number(v[i]) + ")");
  };
  finite(ranger_bias_m, "ranger_bias_m");
  p.require(std::isfinite(post_bias_m), "post_bias_m", "must be finite (got " + format_number(post_bias_m) + ")");
  p.require(!aspect_offset_m.empty(), "aspect_offset_m", "must list at least one aspect bin");
  finite(aspect_offset_m, "aspect_offset_m");
  for (std::size_t i = 0; i < local_offsets.size(); ++i) {
    const LocalEchoOffset& o = local_offsets[i];
    p.require(o.ranger >= 0 && o.heading_index >= 0 && std::isfinite(o.x_m) && std::isfinite(o.y_m) &&
                  std::isfinite(o.offset_m),
              "local_offsets[" + std::to_string(i) + "]", "needs ranger and heading_index >= 0 and finite x_m, y_m, offset_m");
  }
  p.nested("noise", noise.validate());
  positive(covariance_scale, "covariance_scale");
  p.require(std::isfinite(covariance_scale_two_beams) && covariance_scale_two_beams > 0, "covariance_scale_two_beams",
            "must be > 0 (got " + format_number(covariance_scale_two_beams) + ")");
  positive(heading_temperature, "heading_temperature");
  return p.take();
}

std::vector<Problem> AcousticTrilaterationOptions::validate() const {
  Problems p;
  p.nested("hull", hull.validate());
  p.require(std::isfinite(target_depth_offset_m) && std::abs(target_depth_offset_m) <= 1.0, "target_depth_offset_m",
            "must be within [-1, 1] m (got " + format_number(target_depth_offset_m) + ")");
  p.require(!heading_hypotheses_deg.empty(), "heading_hypotheses_deg", "must list at least one heading");
  for (std::size_t i = 0; i < heading_hypotheses_deg.size(); ++i)
    p.require(std::isfinite(heading_hypotheses_deg[i]) && std::abs(heading_hypotheses_deg[i]) <= 180.0,
              "heading_hypotheses_deg[" + std::to_string(i) + "]",
              "must be within [-180, 180] deg (got " + format_number(heading_hypotheses_deg[i]) + ")");
  p.nested("noise", noise.validate());
  p.require(std::isfinite(loss_scale_sigma) && loss_scale_sigma > 0, "loss_scale_sigma",
            "must be > 0 (got " + format_number(loss_scale_sigma) + ")");
  p.require(std::isfinite(association_gate_m) && association_gate_m >= 0, "association_gate_m",
            "must be >= 0 (got " + format_number(association_gate_m) + ")");
  p.require(std::isfinite(association_gate_sigma) && association_gate_sigma >= 0, "association_gate_sigma",
            "must be >= 0 (got " + format_number(association_gate_sigma) + ")");
  p.require(std::isfinite(outlier_cost) && outlier_cost > 0, "outlier_cost",
            "must be > 0 (got " + format_number(outlier_cost) + ")");
  p.require(std::isfinite(cone_margin_deg) && cone_margin_deg >= 0 && cone_margin_deg < 30, "cone_margin_deg",
            "must be in [0, 30) deg (got " + format_number(cone_margin_deg) + ")");
  p.require(std::isfinite(max_age_s) && max_age_s > 0, "max_age_s", "must be > 0 (got " + format_number(max_age_s) + ")");
  p.require(std::isfinite(ping_agreement_m) && ping_agreement_m >= 0, "ping_agreement_m",
            "must be >= 0 (got " + format_number(ping_agreement_m) + ")");
  p.nested("environment_map", environment_map.validate());
  p.require(background_rings >= 1 && background_rings <= 30, "background_rings",
            "must be in [1, 30] (got " + std::to_string(background_rings) + ")");
  p.require(std::isfinite(background_max_incidence_deg) && background_max_incidence_deg > 0 &&
                background_max_incidence_deg <= 90,
            "background_max_incidence_deg", "must be in (0, 90] deg (got " + format_number(background_max_incidence_deg) + ")");
  p.require(std::isfinite(background_gate_m) && background_gate_m >= 0, "background_gate_m",
            "must be >= 0 (got " + format_number(background_gate_m) + ")");
  p.require(std::isfinite(calibration_gate_m) && calibration_gate_m > 0, "calibration_gate_m",
            "must be > 0 (got " + format_number(calibration_gate_m) + ")");
  p.require(std::isfinite(local_offset_bandwidth_m) && local_offset_bandwidth_m >= 0 && local_offset_bandwidth_m <= 2,
            "local_offset_bandwidth_m", "must be in [0, 2] m (got " + format_number(local_offset_bandwidth_m) + ")");
  p.require(std::isfinite(local_offset_prior_weight) && local_offset_prior_weight > 0, "local_offset_prior_weight",
            "must be > 0 (got " + format_number(local_offset_prior_weight) + ")");
  for (std::size_t i = 0; i < covariance_range_edges_m.size(); ++i)
    p.require(std::isfinite(covariance_range_edges_m[i]) && covariance_range_edges_m[i] > 0 &&
                  (i == 0 || covariance_range_edges_m[i] > covariance_range_edges_m[i - 1]),
              "covariance_range_edges_m[" + std::to_string(i) + "]",
              "must be > 0 and increasing (got " + format_number(covariance_range_edges_m[i]) + ")");
  p.require(aspect_bins >= 1 && aspect_bins <= 90, "aspect_bins", "must be in [1, 90] (got " + std::to_string(aspect_bins) + ")");
  p.require(max_iterations >= 1 && max_iterations <= 1000, "max_iterations",
            "must be in [1, 1000] (got " + std::to_string(max_iterations) + ")");
  p.require(std::isfinite(function_tolerance) && function_tolerance > 0, "function_tolerance",
            "must be > 0 (got " + format_number(function_tolerance) + ")");
  p.require(std::isfinite(initial_trust_region_radius) && initial_trust_region_radius > 0, "initial_trust_region_radius",
            "must be > 0 (got " + format_number(initial_trust_region_radius) + ")");
  p.require(std::isfinite(seed_step_deg) && seed_step_deg >= 0.1 && seed_step_deg <= 10, "seed_step_deg",
            "must be in [0.1, 10] deg (got " + format_number(seed_step_deg) + ")");
  p.require(std::isfinite(seed_coarse_step_deg) && seed_coarse_step_deg >= 0 && seed_coarse_step_deg <= 30,
            "seed_coarse_step_deg", "must be in [0, 30] deg (got " + format_number(seed_coarse_step_deg) + ")");
  p.require(starts >= 1 && starts <= 50, "starts", "must be in [1, 50] (got " + std::to_string(starts) + ")");
  p.require(std::isfinite(alternative_cone_slack_deg) && alternative_cone_slack_deg >= 0 && alternative_cone_slack_deg <= 30,
            "alternative_cone_slack_deg", "must be in [0, 30] deg (got " + format_number(alternative_cone_slack_deg) + ")");
  p.require(std::isfinite(sweep_skip_score) && sweep_skip_score >= 0, "sweep_skip_score",
            "must be >= 0 (0: always sweep) (got " + format_number(sweep_skip_score) + ")");
  p.require(std::isfinite(start_skip_score) && start_skip_score >= 0, "start_skip_score",
            "must be >= 0 (0: refine every start) (got " + format_number(start_skip_score) + ")");
  p.require(std::isfinite(heading_temperature) && heading_temperature > 0, "heading_temperature",
            "must be > 0 (got " + format_number(heading_temperature) + ")");
  p.require(!std::isnan(heading_prune_cost) && heading_prune_cost >= 0, "heading_prune_cost",
            "must be >= 0 (inf: refine every heading) (got " + format_number(heading_prune_cost) + ")");
  if (calibration) {
    p.nested("calibration", calibration->validate());
    const std::size_t bands = covariance_range_edges_m.size() + 1;
    const auto per_band = [&](std::size_t n, const char* key, bool one_allowed) {
      p.require(n == bands || (one_allowed && n == 1), std::string("calibration.") + key,
                "must list " + std::to_string(bands) + " values, one per band of covariance_range_edges_m (got " +
                    std::to_string(n) + ")");
    };
    per_band(calibration->covariance_scale.size(), "covariance_scale", true);
    per_band(calibration->heading_temperature.size(), "heading_temperature", false);
    if (!calibration->heading_decisions.empty()) per_band(calibration->heading_decisions.size(), "heading_decisions", false);
    for (std::size_t i = 0; i < calibration->local_offsets.size(); ++i)
      p.require(calibration->local_offsets[i].heading_index < static_cast<int>(heading_hypotheses_deg.size()),
                "calibration.local_offsets[" + std::to_string(i) + "].heading_index",
                "must index heading_hypotheses_deg (" + std::to_string(heading_hypotheses_deg.size()) + " headings)");
  }
  return p.take();
}

struct AcousticTrilateration::State {
  AcousticEchoModel model;
  AcousticCalibration calibration;
};

struct AcousticTrilateration::SolveTrace {
  int target_echoes = 0;
  double best_range_m = 0.0;  ///< range from the head of the best seed of all headings
  /// Per heading hypothesis (options' order): the refined fit's score, a pruned heading's best
  /// seed score (a bound from above), or infinity when it explained fewer than 2 echoes.
  std::vector<double> heading_scores;
  /// The valid estimate's covariance before the calibrated scale: the fits' own and the spread.
  Eigen::Matrix2d within_m2 = Eigen::Matrix2d::Zero(), between_m2 = Eigen::Matrix2d::Zero();
};

AcousticTrilateration::AcousticTrilateration(std::string name, const SensorRig& rig, AcousticTrilaterationOptions options)
    : name_(std::move(name)), options_(std::move(options)) {
  std::vector<std::string> problems;
  for (const auto& p : options_.validate()) problems.push_back(name_ + ": " + p.to_string());
  if (rig.rangers.empty()) problems.push_back(name_ + ": the rig has no rangers");
  const auto& cal = options_.calibration;
  for (std::size_t i = 0; cal && i < cal->local_offsets.size(); ++i)
    if (cal->local_offsets[i].ranger >= static_cast<int>(rig.rangers.size()))
      problems.push_back(name_ + ": calibration.local_offsets[" + std::to_string(i) + "].ranger: the rig has " +
                         std::to_string(rig.rangers.size()) + " rangers");
  if (cal && cal->ranger_bias_m.size() != rig.rangers.size())
    problems.push_back(name_ + ": calibration.ranger_bias_m: must list one bias per ranger of the rig (" +
                       std::to_string(rig.rangers.size()) + "), got " + std::to_string(cal->ranger_bias_m.size()));
  if (!problems.empty()) throw ConfigError(problems);
  const EnvironmentMap map = EnvironmentMap::from_pool(options_.environment_map);
  AcousticCalibration start = cal ? *cal : default_calibration(options_, rig.rangers.size());
  std::stable_sort(start.local_offsets.begin(), start.local_offsets.end(), local_offset_key_less);
  options_.calibration.reset();  // the state holds it; fitted_config() writes it back
  state_ = std::make_shared<State>(State{AcousticEchoModel(rig, options_, map), std::move(start)});
}

YAML::Node AcousticTrilateration::fitted_config(const std::string& /*dir*/) const {
  AcousticTrilaterationOptions o = options_;
  o.calibrate = false;
  o.calibration = state_->calibration;
  return estimator_config("acoustic_trilateration", name_, config::to_yaml(o));
}

AcousticTrilateration::~AcousticTrilateration() = default;
AcousticTrilateration::AcousticTrilateration(const AcousticTrilateration&) = default;

const AcousticCalibration& AcousticTrilateration::calibration() const { return state_->calibration; }

std::unique_ptr<Estimator> AcousticTrilateration::clone() const { return std::make_unique<AcousticTrilateration>(*this); }

std::size_t AcousticTrilateration::range_band(double range_m) const {
  std::size_t k = 0;
  while (k < options_.covariance_range_edges_m.size() && range_m >= options_.covariance_range_edges_m[k]) ++k;
  return std::min(k, state_->calibration.covariance_scale.size() - 1);
}

double AcousticTrilateration::range_of(const Eigen::Vector2d& xy_m) const {
  return (xy_m - state_->model.beams().front().origin_world_m.head<2>()).norm();
}

Estimate AcousticTrilateration::estimate_impl(const Observation& obs) { return solve(obs, nullptr); }

Estimate AcousticTrilateration::solve(const Observation& obs, SolveTrace* trace) const {
  const AcousticEchoModel& model = state_->model;
  const AcousticCalibration& cal = state_->calibration;
  RangeReadings readings;
  if (auto why = model.readings(*obs.ranges, readings)) return Estimate::invalid(*why, InvalidReason::kBadInput);
  std::vector<EchoClass> classes;
  if (auto why = model.classify(readings, classes)) return Estimate::invalid(*why, InvalidReason::kBadInput);
  const Eigen::VectorXd& ranges = readings.range_m;
  const auto candidates = std::count(classes.begin(), classes.end(), EchoClass::kCandidate);
  if (candidates < 2)
    return Estimate::invalid(std::to_string(candidates) + " echo(es) not explained by the background: the leader needs 2 beams");

  const auto starts = seed_positions(model, ranges, classes);
  // Score every heading's seeds first; refine only the headings whose best seed is within
  // heading_prune_cost temperatures of the best seed of all (the others could not carry
  // posterior weight). The temperature is the calibrated one at the best seed's range.
  std::vector<RankedSeeds> ranked;
  for (double h : options_.heading_hypotheses_deg) ranked.push_back(rank_seeds(model, cal, ranges, classes, h * kDeg, starts));
  const RankedSeeds* lead = &*std::min_element(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
    return a.best_score() < b.best_score();
  });
  const double best_seed = lead->best_score();
  const double best_range = std::isfinite(best_seed) ? range_of(lead->seeds[lead->order.front()].second.xy) : 0.0;
  const double temperature = cal.heading_temperature[std::min(range_band(best_range), cal.heading_temperature.size() - 1)];
  std::vector<HeadingFit> fits;
  std::array<bool, 3> seen = {false, false, false};  // directions whose probability the fits decide
  if (trace) trace->heading_scores.clear(), trace->best_range_m = best_range;
  for (const RankedSeeds& r : ranked) {
    const bool pruned = !(r.best_score() <= best_seed + options_.heading_prune_cost * temperature);
    if (pruned && std::isfinite(r.best_score())) seen[static_cast<std::size_t>(direction_of_heading(r.heading_rad))] = true;
    HeadingFit f;
    if (!pruned) f = refine_seeds(model, cal, ranges, classes, r, false);
    if (trace)
      trace->heading_scores.push_back(pruned ? r.best_score() : f.solved ? f.score : std::numeric_limits<double>::infinity());
    if (f.solved) fits.push_back(std::move(f));
  }
  if (options_.association_alternatives != AssociationAlternatives::kNone)
    add_association_alternatives(model, cal, ranges, classes, temperature, fits, trace ? &trace->heading_scores : nullptr);
  if (fits.empty()) return Estimate::invalid("fewer than 2 echoes fit one leader pose");
  const auto best = std::min_element(fits.begin(), fits.end(), [](const auto& a, const auto& b) { return a.score < b.score; });
  if (trace) trace->target_echoes = best->target_echoes;
  if (best->target_echoes == 2 && best->cone_violations > 0)
    return Estimate::invalid("two beams on the leader and the beam cones contradict the fit");

  const auto mixture = mix_headings(model, fits, temperature);
  if (!mixture) return Estimate::invalid("the fit's covariance is rank-deficient");
  const std::vector<double>& w = mixture->weight;
  const Eigen::Vector2d& mean = mixture->mean_m;
  const double scale =
      best->target_echoes >= 3 ? cal.covariance_scale[range_band(range_of(mean))] : cal.covariance_scale_two_beams;
  if (trace) trace->within_m2 = mixture->within_m2, trace->between_m2 = mixture->between_m2;
  Eigen::Matrix2d cov = options_.covariance_scale_spread ? Eigen::Matrix2d(scale * mixture->covariance_m2)
                                                         : Eigen::Matrix2d(scale * mixture->within_m2 + mixture->between_m2);
  cov = 0.5 * (cov + cov.transpose());
  if (!cov.allFinite() || cov.determinant() <= 0 || cov(0, 0) <= 0)
    return Estimate::invalid("the fit's covariance is not positive definite");

  Estimate e;
  e.valid = true;
  e.position_world_m = mean;
  e.covariance_m2 = cov;
  std::array<double, 3> p = {0.0, 0.0, 0.0};
  for (std::size_t k = 0; k < fits.size(); ++k) {
    const auto d = static_cast<std::size_t>(direction_of_heading(fits[k].heading_rad));
    p[d] += w[k];
    seen[d] = true;
  }
  // Every direction needs a hypothesis that was fitted or pruned as far worse; else they stay uniform.
  if (options_.direction_from_heading && seen[0] && seen[1] && seen[2]) e.direction_prob = p;
  e.d = e.direction_prob[2] + 0.5 * e.direction_prob[1];
  const auto top = std::max_element(w.begin(), w.end());
  if (*top >= 0.9) e.heading_rad = fits[static_cast<std::size_t>(top - w.begin())].heading_rad;
  return e;
}

void AcousticTrilateration::fit(const LabelledSource& train) {
  if (!options_.calibrate) return;
  auto state = std::make_shared<State>(*state_);
  state->calibration = calibrate_echoes(state->model, train, state->calibration);
  const std::size_t bands = options_.covariance_range_edges_m.size() + 1;
  state->calibration.heading_temperature.assign(bands, options_.heading_temperature);
  state->calibration.heading_decisions.assign(bands, 0);
  state->calibration.covariance_scale.assign(bands, 1.0);
  state->calibration.covariance_scale_two_beams = 1.0;
  state_ = state;  // copies made before fit() keep their calibration; solve() below reads this one
  if (state->calibration.echoes_used == 0) return;
  if (options_.calibrate_heading_temperature) calibrate_heading_temperature(train, *state);
  if (options_.calibrate_covariance) calibrate_covariance(train, *state);
}

namespace {

// solve() on a training frame; a frame that throws (broken input) is skipped like an invalid one.
template <class Solve>
Estimate solve_training_frame(const Solve& solve) {
  try {
    return solve();
  } catch (const std::exception&) {
    return Estimate::invalid("training frame skipped");
  }
}

}  // namespace

void AcousticTrilateration::calibrate_heading_temperature(const LabelledSource& train, State& state) const {
  // Each valid training estimate whose leader holds one of the hypothesised headings is one
  // decision: the hypotheses' scores and the true one.
  const std::size_t bands = state.calibration.heading_temperature.size();
  std::vector<std::vector<ScoredDecision>> decisions(bands);
  train.for_each([&](const Observation& obs, const GroundTruth& truth) {
    const int k = state.model.nearest_heading_index(truth.heading_rad);
    if (!obs.ranges || k < 0) return;
    SolveTrace trace;
    if (!solve_training_frame([&] { return solve(obs, &trace); }).valid) return;
    decisions[range_band(trace.best_range_m)].push_back(ScoredDecision{trace.heading_scores, k});
  });
  TemperatureSearch search;
  search.min_temperature = 0.25;
  search.max_temperature = 20.0;
  for (std::size_t b = 0; b < bands; ++b) {
    state.calibration.heading_temperature[b] = fit_softmax_temperature(decisions[b], options_.heading_temperature, search);
    state.calibration.heading_decisions[b] = decisions[b].size();
  }
}

void AcousticTrilateration::calibrate_covariance(const LabelledSource& train, State& state) const {
  // Each valid training estimate's error against its unscaled covariance (the scales are 1 here).
  const std::size_t bands = state.calibration.covariance_scale.size();
  std::vector<std::vector<MixtureError>> three(bands);
  std::vector<MixtureError> two;
  train.for_each([&](const Observation& obs, const GroundTruth& truth) {
    if (!obs.ranges) return;
    SolveTrace trace;
    const Estimate e = solve_training_frame([&] { return solve(obs, &trace); });
    if (!e.valid) return;
    MixtureError m;
    m.error_m = e.position_world_m - Eigen::Vector2d(truth.x_m, truth.y_m);
    m.within_m2 = options_.covariance_scale_spread ? e.covariance_m2 : trace.within_m2;
    m.between_m2 = options_.covariance_scale_spread ? Eigen::Matrix2d::Zero() : trace.between_m2;
    (trace.target_echoes >= 3 ? three[range_band(range_of(e.position_world_m))] : two).push_back(m);
  });
  for (std::size_t k = 0; k < bands; ++k) state.calibration.covariance_scale[k] = mixture_coverage_scale(three[k]);
  state.calibration.covariance_scale_two_beams = mixture_coverage_scale(two);
}

void register_acoustic_trilateration(EstimatorRegistry& registry) {
  registry.add("acoustic_trilateration",
               "robust least squares (Ceres) over the leader's position from the rangers' echoes, with a hull model, "
               "background gating and beam cones",
               [](const EstimatorSpec& spec) -> std::unique_ptr<Estimator> {
                 if (spec.rig == nullptr) throw ConfigError({spec.source + ": " + spec.path + ": the estimator needs a rig"});
                 auto o = config::load<AcousticTrilaterationOptions>(spec.options, spec.source, spec.path);
                 return std::make_unique<AcousticTrilateration>(spec.name, *spec.rig, std::move(o));
               },
               [] { return config::to_yaml(AcousticTrilaterationOptions{}); });
}

}  // namespace trifuse::geometry
