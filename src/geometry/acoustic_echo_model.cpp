#include "acoustic_echo_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "trifuse/core/range_consensus.hpp"

namespace trifuse::geometry {

namespace {

constexpr double kDeg = M_PI / 180.0;

int part_count(const LeaderHullOptions& hull) { return hull.model_posts ? kHullPartCount : 3; }

}  // namespace

AcousticCalibration default_calibration(const AcousticTrilaterationOptions& o, std::size_t rangers) {
  AcousticCalibration cal;
  cal.ranger_bias_m.assign(rangers, 0.0);
  cal.aspect_offset_m.assign(static_cast<std::size_t>(std::max(1, o.aspect_bins)), 0.0);
  cal.noise = o.noise;
  cal.heading_temperature.assign(o.covariance_range_edges_m.size() + 1, o.heading_temperature);
  return cal;
}

AcousticEchoModel::AcousticEchoModel(const SensorRig& rig, const AcousticTrilaterationOptions& o,
                                     const EnvironmentMap& map)
    : options_(o) {
  BeamBackgroundSampling sampling;
  sampling.rings = o.background_rings;
  sampling.max_incidence_deg = o.background_max_incidence_deg;
  const auto backgrounds = predict_beam_backgrounds(map, rig, sampling);
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  for (std::size_t i = 0; i < rig.rangers.size(); ++i) {
    const Ranger& r = rig.rangers[i];
    AcousticBeam b;
    b.origin_world_m = T * r.position_head_m;
    b.axis_world = (T.linear() * r.axis_head()).normalized();
    b.half_angle_rad = r.half_angle_deg * kDeg;
    b.min_range_m = r.min_range_m;
    b.max_range_m = r.max_range_m;
    b.background = backgrounds[i];
    b.cos_outer_edge = std::cos(b.half_angle_rad + o.cone_margin_deg * kDeg);
    b.cos_inner_edge = std::cos(std::max(0.0, b.half_angle_rad - o.cone_margin_deg * kDeg));
    beams_.push_back(b);
  }
  target_z_m_ = T.translation().z() + o.target_depth_offset_m;
  audible_parts_ = {HullPart::kHull, HullPart::kThrusterPort, HullPart::kThrusterStarboard};
  if (o.hull.model_posts && o.silent_cone_excludes_posts)
    audible_parts_.insert(audible_parts_.end(), {HullPart::kPostPort, HullPart::kPostStarboard});
  for (HullPart p : audible_parts_) audible_[static_cast<std::size_t>(p)] = true;
  const auto& h = o.heading_hypotheses_deg;
  for (std::size_t i = 0; i < h.size(); ++i) {
    heading_rad_.push_back(h[i] * kDeg);
    heading_axes_.emplace_back(heading_rad_.back());
    for (std::size_t j = 0; j < i; ++j)
      distinct_headings_ = distinct_headings_ && std::abs(std::remainder(h[i] - h[j], 360.0)) > 2.0;
  }
}

std::optional<std::string> AcousticEchoModel::classify(const RangeReadings& in, std::vector<EchoClass>& out) const {
  const auto n = static_cast<Eigen::Index>(beams_.size());
  if (in.range_m.size() != n)
    return "expected " + std::to_string(n) + " ranger readings, got " + std::to_string(in.range_m.size());
  if (in.age_s.size() != 0 && in.age_s.size() != n)
    return "expected " + std::to_string(n) + " reading ages, got " + std::to_string(in.age_s.size());
  out.assign(beams_.size(), EchoClass::kNoEcho);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double r = in.range_m[i];
    if (std::isinf(r)) return "ranger " + std::to_string(i) + " reads an infinite range";
    if (r < 0) return "ranger " + std::to_string(i) + " reads a negative range";
    const double age = in.age_s.size() == n ? in.age_s[i] : 0.0;
    if (std::isinf(age) || age < 0) return "ranger " + std::to_string(i) + " has an invalid reading age";
    if (std::isnan(r)) continue;
    const AcousticBeam& b = beams_[static_cast<std::size_t>(i)];
    if (age > options_.max_age_s) {
      out[i] = EchoClass::kStale;
    } else if (r < b.min_range_m || r > b.max_range_m) {
      out[i] = EchoClass::kOutOfLimits;
    } else if (b.background.audible() && r >= b.background.nearest_m - options_.background_gate_m) {
      // Consistent with the background, or beyond its first audible surface, where no leader
      // inside the pool can be.
      out[i] = EchoClass::kBackground;
    } else {
      out[i] = EchoClass::kCandidate;
    }
  }
  return std::nullopt;
}

std::optional<std::string> AcousticEchoModel::readings(const RangeReadings& in, RangeReadings& out) const {
  if (!options_.ping_consensus) {
    out.range_m = in.range_m;
    out.age_s = in.age_s;
    return std::nullopt;
  }
  return consensus_ranges(in, RangeConsensusOptions{options_.ping_agreement_m, options_.max_age_s}, out);
}

double AcousticEchoModel::sigma_m(double r, const AcousticCalibration& cal) const {
  const double noise = cal.noise.sigma_floor_m + cal.noise.sigma_per_m * std::max(0.0, r);
  return std::sqrt(noise * noise + cal.noise.model_error_m * cal.noise.model_error_m);
}

int AcousticEchoModel::heading_index(double heading) const {
  // The estimator asks with a hypothesis' own angle: found by equality where the hypotheses are
  // too far apart (> 2 deg) for another to be within 1 deg of it; the search below otherwise.
  if (distinct_headings_)
    for (std::size_t k = 0; k < heading_rad_.size(); ++k)
      if (heading == heading_rad_[k]) return static_cast<int>(k);
  for (std::size_t k = 0; k < heading_rad_.size(); ++k)
    if (std::abs(std::remainder(heading - heading_rad_[k], 2 * M_PI)) < 1.0 * kDeg) return static_cast<int>(k);
  return -1;
}

HeadingAxes AcousticEchoModel::axes(double heading) const {
  for (std::size_t k = 0; k < heading_rad_.size(); ++k)
    if (heading == heading_rad_[k]) return heading_axes_[k];
  return HeadingAxes(heading);
}

int AcousticEchoModel::nearest_heading_index(double heading) const {
  const auto& h = options_.heading_hypotheses_deg;
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity(), half_gap = 180.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double d = std::abs(std::remainder(heading / kDeg - h[i], 360.0));
    if (d < best_d) best_d = d, best = static_cast<int>(i);
    for (std::size_t j = i + 1; j < h.size(); ++j)
      half_gap = std::min(half_gap, 0.5 * std::abs(std::remainder(h[i] - h[j], 360.0)));
  }
  return best_d < half_gap ? best : -1;
}

double AcousticEchoModel::correction_m(int ranger, HullPart part, double aspect, const Eigen::Vector2d& xy,
                                       double heading, const AcousticCalibration& cal, const Eigen::Vector2d* exclude) const {
  const double global = global_correction_m(ranger, part, aspect, cal);
  const double bw = options_.local_offset_bandwidth_m;
  if (bw <= 0 || cal.local_offsets.empty()) return global;
  const int h = heading_index(heading);
  if (h < 0) return global;
  const bool body = is_body_part(part);
  const double cut2 = 9.0 * bw * bw;
  double sw = options_.local_offset_prior_weight, swm = 0.0;
  // The offsets are sorted by (ranger, heading, kind): visit only this one's.
  const auto [first, last] =
      std::equal_range(cal.local_offsets.begin(), cal.local_offsets.end(), LocalEchoOffset{ranger, h, body},
                       [](const LocalEchoOffset& a, const LocalEchoOffset& b) { return local_offset_key_less(a, b); });
  for (auto it = first; it != last; ++it) {
    const LocalEchoOffset& o = *it;
    const double dx = o.x_m - xy.x(), dy = o.y_m - xy.y();
    const double d2 = dx * dx + dy * dy;
    if (d2 > cut2) continue;
    if (exclude && std::abs(o.x_m - exclude->x()) < 1e-9 && std::abs(o.y_m - exclude->y()) < 1e-9) continue;
    const double w = std::exp(-0.5 * d2 / (bw * bw));
    sw += w;
    swm += w * o.offset_m;
  }
  return global + swm / sw;
}

double AcousticEchoModel::global_correction_m(int ranger, HullPart part, double aspect, const AcousticCalibration& cal) const {
  if (!is_body_part(part)) return cal.post_bias_m;
  double c = ranger < static_cast<int>(cal.ranger_bias_m.size()) ? cal.ranger_bias_m[static_cast<std::size_t>(ranger)] : 0.0;
  const auto& t = cal.aspect_offset_m;
  if (t.empty()) return c;
  // Linear interpolation between bin centres over 0..90 deg (clamped beyond).
  const double width = 90.0 / static_cast<double>(t.size());
  const double u = std::clamp(aspect / kDeg, 0.0, 90.0) / width - 0.5;
  if (u <= 0) return c + t.front();
  const auto k = static_cast<std::size_t>(u);
  if (k + 1 >= t.size()) return c + t.back();
  const double w = u - static_cast<double>(k);
  return c + (1 - w) * t[k] + w * t[k + 1];
}

double AcousticEchoModel::part_range_m(int ranger, HullPart part, const Eigen::Vector2d& xy, double heading) const {
  return hull_part_range(options_.hull, part, beams_[static_cast<std::size_t>(ranger)].origin_world_m, xy.x(), xy.y(),
                         target_z_m_, heading);
}

double AcousticEchoModel::part_off_axis_rad(int ranger, HullPart part, const Eigen::Vector2d& xy, double heading) const {
  const AcousticBeam& b = beams_[static_cast<std::size_t>(ranger)];
  double q[3];
  hull_part_range(options_.hull, part, b.origin_world_m, xy.x(), xy.y(), target_z_m_, heading, q);
  return off_axis_rad(b.origin_world_m, b.axis_world, Eigen::Vector3d(q[0], q[1], q[2]));
}

std::optional<EchoAssociation> AcousticEchoModel::associate(int ranger, double range_m, const Eigen::Vector2d& xy,
                                                            double heading, const AcousticCalibration& cal,
                                                            double gate_m) const {
  return associate(ranger, range_m, xy, heading, HeadingAxes(heading), cal, gate_m);
}

AcousticEchoModel::EchoCandidates AcousticEchoModel::echo_candidates(int ranger, double range_m, const Eigen::Vector2d& xy,
                                                                     const HeadingAxes& axes, double gate_m,
                                                                     const AcousticCalibration& cal,
                                                                     double cos_outer_edge) const {
  const AcousticBeam& b = beams_[static_cast<std::size_t>(ranger)];
  EchoCandidates out;
  out.sigma_m = sigma_m(range_m, cal);
  out.gate_m = gate_m + options_.association_gate_sigma * out.sigma_m;
  out.parts = part_count(options_.hull);
  bool inside[kHullPartCount];
  double nearest_m = std::numeric_limits<double>::infinity();  // the nearest audible part surely in the cone
  for (int k = 0; k < out.parts; ++k) {
    const auto part = static_cast<HullPart>(k);
    double q[3];
    out.model_m[k] = hull_part_range(options_.hull, part, b.origin_world_m, xy.x(), xy.y(), target_z_m_, axes, q);
    const Eigen::Vector3d nearest(q[0], q[1], q[2]);
    inside[k] = cos_off_axis_exceeds(b.origin_world_m, b.axis_world, nearest, cos_outer_edge);
    if (cos_outer_edge != b.cos_outer_edge)
      out.beyond_edge[k] = !cos_off_axis_exceeds(b.origin_world_m, b.axis_world, nearest, b.cos_outer_edge);
    // A blocker must be one the ranger can hear: audible, surely inside, within its range limits.
    if (options_.first_echo_nearest && inside[k] && out.model_m[k] < nearest_m && is_audible(part) &&
        out.model_m[k] >= b.min_range_m && out.model_m[k] <= b.max_range_m &&
        cos_off_axis_exceeds(b.origin_world_m, b.axis_world, nearest, b.cos_inner_edge))
      nearest_m = out.model_m[k];
  }
  // The first echo comes off the nearest surface: not off a part behind one surely in the cone.
  for (int k = 0; k < out.parts; ++k) out.may_ring[k] = inside[k] && !(out.model_m[k] > nearest_m + out.gate_m);
  return out;
}

std::optional<EchoAssociation> AcousticEchoModel::associate(int ranger, double range_m, const Eigen::Vector2d& xy,
                                                            double heading, const HeadingAxes& axes,
                                                            const AcousticCalibration& cal, double gate_m) const {
  const AcousticBeam& b = beams_[static_cast<std::size_t>(ranger)];
  const EchoCandidates e = echo_candidates(ranger, range_m, xy, axes, gate_m, cal, b.cos_outer_edge);
  double aspect = NAN;  // needed only once a part may ring the beam
  std::optional<EchoAssociation> best;
  double best_err = e.gate_m;
  double corr[2] = {NAN, NAN};  // body, post: the same for every part of a kind
  for (int k = 0; k < e.parts; ++k) {
    if (!e.may_ring[k]) continue;
    const auto part = static_cast<HullPart>(k);
    double& c = corr[is_body_part(part) ? 0 : 1];
    if (std::isnan(aspect)) aspect = aspect_rad(b.origin_world_m, xy.x(), xy.y(), axes);
    if (std::isnan(c)) c = correction_m(ranger, part, aspect, xy, heading, cal);
    const double corrected = range_m - c;
    const double err = std::abs(corrected - e.model_m[k]);
    if (err <= best_err) {
      best_err = err;
      best = EchoAssociation{part, e.model_m[k], corrected, e.sigma_m};
    }
  }
  return best;
}

std::vector<EchoAssociation> AcousticEchoModel::associations(int ranger, double range_m, const Eigen::Vector2d& xy,
                                                             double heading, const AcousticCalibration& cal,
                                                             double gate_m, double cone_slack_rad) const {
  const HeadingAxes axes = this->axes(heading);
  const AcousticBeam& b = beams_[static_cast<std::size_t>(ranger)];
  const double edge = cone_slack_rad > 0 ? std::cos(b.half_angle_rad + options_.cone_margin_deg * kDeg + cone_slack_rad)
                                         : b.cos_outer_edge;
  const EchoCandidates e = echo_candidates(ranger, range_m, xy, axes, gate_m, cal, edge);
  const double aspect = aspect_rad(b.origin_world_m, xy.x(), xy.y(), axes);
  double corr[2] = {NAN, NAN};  // body, post: the same for every part of a kind, as in associate()
  std::vector<EchoAssociation> out;
  for (int k = 0; k < e.parts; ++k) {
    if (!e.may_ring[k]) continue;
    const auto part = static_cast<HullPart>(k);
    if (cone_slack_rad > 0 && !e.beyond_edge[k]) continue;  // only the parts beside the cone
    double& c = corr[is_body_part(part) ? 0 : 1];
    if (std::isnan(c)) c = correction_m(ranger, part, aspect, xy, heading, cal);
    const double corrected = range_m - c;
    if (std::abs(corrected - e.model_m[k]) <= e.gate_m) out.push_back(EchoAssociation{part, e.model_m[k], corrected, e.sigma_m});
  }
  return out;
}

bool AcousticEchoModel::audible_part_inside_cone(int ranger, const Eigen::Vector2d& xy, double heading) const {
  return audible_part_inside_cone(ranger, xy, HeadingAxes(heading));
}

bool AcousticEchoModel::audible_part_inside_cone(int ranger, const Eigen::Vector2d& xy, const HeadingAxes& axes) const {
  const AcousticBeam& b = beams_[static_cast<std::size_t>(ranger)];
  for (HullPart part : audible_parts_) {
    double q[3];
    const double r = hull_part_range(options_.hull, part, b.origin_world_m, xy.x(), xy.y(), target_z_m_, axes, q);
    if (r < b.min_range_m || r > b.max_range_m) continue;
    if (cos_off_axis_exceeds(b.origin_world_m, b.axis_world, Eigen::Vector3d(q[0], q[1], q[2]), b.cos_inner_edge)) return true;
  }
  return false;
}

}  // namespace trifuse::geometry
