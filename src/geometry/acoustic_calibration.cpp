#include "acoustic_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "trifuse/core/coverage.hpp"

namespace trifuse::geometry {

namespace {

// One training echo attributed to the leader.
struct Group {
  int ranger = 0;
  bool body = true;
  int heading_index = -1;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;
};

struct Sample {
  int ranger = 0;
  bool body = true;
  int bin = 0;
  double aspect_rad = 0.0;
  double resid_m = 0.0;  ///< reading - model range at the true pose (uncorrected)
  double range_m = 0.0;
  std::size_t group = 0;  ///< (case, ranger, part)
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  const double hi = *mid;
  return 0.5 * (hi + *std::max_element(v.begin(), mid));
}

double mad_sd(const std::vector<double>& v) {
  const double m = median(v);
  std::vector<double> d;
  d.reserve(v.size());
  for (double x : v) d.push_back(std::abs(x - m));
  return 1.4826 * median(d);
}

std::vector<Sample> collect(const AcousticEchoModel& model, const LabelledSource& train, int bins,
                            std::vector<Group>& group_info) {
  const AcousticCalibration none = default_calibration(model.options(), model.beams().size());
  std::vector<Sample> out;
  std::map<std::tuple<std::string, int, int>, std::size_t> groups;
  std::vector<EchoClass> classes;
  RangeReadings readings;
  train.for_each([&](const Observation& obs, const GroundTruth& truth) {
    if (!obs.ranges || model.readings(*obs.ranges, readings) || model.classify(readings, classes)) return;
    const Eigen::Vector2d xy(truth.x_m, truth.y_m);
    for (std::size_t i = 0; i < classes.size(); ++i) {
      if (classes[i] != EchoClass::kCandidate) continue;
      const int ri = static_cast<int>(i);
      const double r = readings.range_m[ri];
      const auto a = model.associate(ri, r, xy, truth.heading_rad, none, model.options().calibration_gate_m);
      if (!a) continue;
      Sample s;
      s.ranger = ri;
      s.body = is_body_part(a->part);
      const double aspect = aspect_rad(model.beams()[i].origin_world_m, xy.x(), xy.y(), truth.heading_rad);
      s.bin = std::clamp(static_cast<int>(aspect / (M_PI / 2) * bins), 0, bins - 1);
      s.aspect_rad = aspect;
      s.resid_m = r - a->model_range_m;
      s.range_m = r;
      const auto key = std::make_tuple(obs.source, ri, s.body ? 0 : 1);
      const auto [it, added] = groups.emplace(key, groups.size());
      s.group = it->second;
      if (added) group_info.push_back(Group{ri, s.body, model.heading_index(truth.heading_rad), xy, truth.heading_rad});
      out.push_back(s);
    }
  });
  return out;
}

// Backfits per-ranger biases and per-aspect-bin offsets of the body echoes.
void fit_offsets(const std::vector<Sample>& samples, AcousticCalibration& cal) {
  const std::size_t bins = cal.aspect_offset_m.size();
  for (int round = 0; round < 4; ++round) {
    std::vector<std::vector<double>> by_ranger(cal.ranger_bias_m.size()), by_bin(bins);
    for (const Sample& s : samples) {
      if (!s.body) continue;
      by_ranger[static_cast<std::size_t>(s.ranger)].push_back(s.resid_m - cal.aspect_offset_m[static_cast<std::size_t>(s.bin)]);
    }
    for (std::size_t i = 0; i < by_ranger.size(); ++i)
      if (!by_ranger[i].empty()) cal.ranger_bias_m[i] = median(by_ranger[i]);
    for (const Sample& s : samples)
      if (s.body) by_bin[static_cast<std::size_t>(s.bin)].push_back(s.resid_m - cal.ranger_bias_m[static_cast<std::size_t>(s.ranger)]);
    for (std::size_t k = 0; k < bins; ++k) cal.aspect_offset_m[k] = by_bin[k].size() >= 10 ? median(by_bin[k]) : 0.0;
    // Empty bins take their nearest filled neighbour's offset.
    for (std::size_t k = 0; k < bins; ++k) {
      if (by_bin[k].size() >= 10) continue;
      for (std::size_t d = 1; d < bins; ++d) {
        if (k >= d && by_bin[k - d].size() >= 10) { cal.aspect_offset_m[k] = cal.aspect_offset_m[k - d]; break; }
        if (k + d < bins && by_bin[k + d].size() >= 10) { cal.aspect_offset_m[k] = cal.aspect_offset_m[k + d]; break; }
      }
    }
  }
  std::vector<double> post;
  for (const Sample& s : samples)
    if (!s.body) post.push_back(s.resid_m);
  if (post.size() >= 10) cal.post_bias_m = median(post);
}

// The median residual (after the global corrections) of each (case, ranger, body/post) group,
// recorded at the case's position and heading for the kernel-smoothed local offsets.
void fit_local_offsets(const AcousticEchoModel& model, const std::vector<Sample>& samples,
                       const std::vector<Group>& groups, AcousticCalibration& cal) {
  cal.local_offsets.clear();
  if (model.options().local_offset_bandwidth_m <= 0) return;
  std::vector<std::vector<double>> resid(groups.size());
  for (const Sample& s : samples) {
    const Group& g = groups[s.group];
    const HullPart part = g.body ? HullPart::kHull : HullPart::kPostPort;
    resid[s.group].push_back(s.resid_m - model.global_correction_m(s.ranger, part, s.aspect_rad, cal));
  }
  for (std::size_t k = 0; k < groups.size(); ++k) {
    if (resid[k].size() < 3 || groups[k].heading_index < 0) continue;
    cal.local_offsets.push_back(LocalEchoOffset{groups[k].ranger, groups[k].heading_index, groups[k].body, groups[k].xy.x(),
                                                groups[k].xy.y(), median(resid[k]), resid[k].size()});
  }
  std::stable_sort(cal.local_offsets.begin(), cal.local_offsets.end(), local_offset_key_less);
}

// Noise SD = a + b r from the spread within each (case, ranger, part) group; the model error
// from the spread of the groups' medians beyond what the noise explains, each group corrected
// without its own local offset (what a leader at a new position meets).
void fit_noise(const AcousticEchoModel& model, const std::vector<Sample>& samples, const std::vector<Group>& group_info,
               AcousticCalibration& cal) {
  const std::size_t groups = group_info.size();
  std::vector<std::vector<double>> resid(groups), range(groups);
  for (const Sample& s : samples) {
    const Group& g = group_info[s.group];
    const HullPart part = g.body ? HullPart::kHull : HullPart::kPostPort;
    const double c = model.correction_m(s.ranger, part, s.aspect_rad, g.xy, g.heading_rad, cal, &g.xy);
    resid[s.group].push_back(s.resid_m - c);
    range[s.group].push_back(s.range_m);
  }
  double sw = 0, sr = 0, ss = 0, srr = 0, srs = 0, excess = 0;
  std::vector<double> medians;
  for (std::size_t g = 0; g < groups; ++g) {
    const double n = static_cast<double>(resid[g].size());
    if (n < 8) continue;
    const double sd = mad_sd(resid[g]), r = median(range[g]);
    sw += n, sr += n * r, ss += n * sd, srr += n * r * r, srs += n * r * sd;
    medians.push_back(median(resid[g]));
    excess += M_PI / 2 * sd * sd / n;
  }
  if (medians.size() < 3) return;
  const double det = sw * srr - sr * sr;
  double b = det > 1e-12 ? (sw * srs - sr * ss) / det : 0.0;
  b = std::max(0.0, b);
  const double a = std::max(0.0005, (ss - b * sr) / sw);
  cal.noise.sigma_floor_m = a;
  cal.noise.sigma_per_m = b;
  const double spread = mad_sd(medians);
  const double var = spread * spread - excess / static_cast<double>(medians.size());
  cal.noise.model_error_m = std::max(0.0005, std::sqrt(std::max(0.0, var)));
}

}  // namespace

AcousticCalibration calibrate_echoes(const AcousticEchoModel& model, const LabelledSource& train,
                                     const AcousticCalibration& start) {
  AcousticCalibration cal = start;
  const int bins = static_cast<int>(cal.aspect_offset_m.size());
  std::vector<Group> groups;
  const auto samples = collect(model, train, bins, groups);
  cal.echoes_used = samples.size();
  if (samples.empty()) return cal;  // nothing to learn from: keep the defaults
  fit_offsets(samples, cal);
  fit_local_offsets(model, samples, groups, cal);
  fit_noise(model, samples, groups, cal);
  return cal;
}

double coverage_scale(std::vector<double> d2) {
  if (d2.size() < 20) return 1.0;
  return std::clamp(scale_to_cover(std::move(d2)), 0.2, 50.0);
}

namespace {

// Mahalanobis^2 of e against s W + B (infinity when that is not positive definite).
double mixture_d2(const MixtureError& e, double s) {
  const Eigen::Matrix2d c = s * e.within_m2 + e.between_m2;
  const double det = c.determinant();
  if (!(det > 0) || !(c(0, 0) > 0)) return std::numeric_limits<double>::infinity();
  return e.error_m.dot(c.inverse() * e.error_m);
}

// The smallest s in [lo, hi] whose ellipse holds the error; hi when none does. Without spread
// d2(s) = d2(1) / s, in closed form; with it by log bisection.
double holding_scale(const MixtureError& e, double lo, double hi) {
  if (e.between_m2.isZero(0.0)) return std::clamp(mixture_d2(e, 1.0) / kChi2TwoDof95, lo, hi);
  if (inside_95_ellipse(mixture_d2(e, lo))) return lo;
  if (!inside_95_ellipse(mixture_d2(e, hi))) return hi;
  for (int k = 0; k < 60; ++k) {
    const double mid = std::sqrt(lo * hi);
    (inside_95_ellipse(mixture_d2(e, mid)) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

double mixture_coverage_scale(const std::vector<MixtureError>& errors) {
  if (errors.size() < 20) return 1.0;
  // Each error's own scale, found within the clamp (beyond it the clamp decides anyway); the
  // nearest-rank quantile of them is the share's scale, since each error's Mahalanobis^2 falls
  // monotonically as s grows.
  std::vector<double> s;
  s.reserve(errors.size());
  // scale_to_cover of s_i * chi2 is the nearest-rank quantile of the s_i.
  for (const MixtureError& e : errors) s.push_back(holding_scale(e, 0.2, 50.0) * kChi2TwoDof95);
  return std::clamp(scale_to_cover(std::move(s)), 0.2, 50.0);
}

}  // namespace trifuse::geometry
