#include "trifuse/fusion/kalman_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <spdlog/spdlog.h>

#include "members.hpp"
#include "persistent_error.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/coverage.hpp"
#include "trifuse/core/thread_budget.hpp"

namespace trifuse::fusion {

std::vector<Problem> KalmanFusionOptions::validate() const {
  Problems p;
  p.require(member.IsMap() && member["type"].IsDefined(), "member", "must be a mapping {type: ...}");
  p.require(accel_sd_mps2 > 0, "accel_sd_mps2", "must be > 0 (got " + format_number(accel_sd_mps2) + ")");
  p.require(initial_velocity_sd_mps > 0, "initial_velocity_sd_mps", "must be > 0");
  p.require(gate_chi2 > 0, "gate_chi2", "must be > 0");
  p.require(max_rejections >= 1, "max_rejections", "must be >= 1");
  p.require(direction_stay >= 1.0 / 3 && direction_stay <= 1.0, "direction_stay", "must be in [1/3, 1]");
  p.require(timeouts.camera_s >= 0, "timeouts.camera_s", "must be >= 0");
  p.require(timeouts.acoustic_s >= 0, "timeouts.acoustic_s", "must be >= 0");
  p.require(timeouts.pressure_s >= 0, "timeouts.pressure_s", "must be >= 0");
  p.require(adaptive_noise.window >= 0 && adaptive_noise.window <= 100000, "adaptive_noise.window",
            "must be in [0, 100000] (got " + std::to_string(adaptive_noise.window) + ")");
  p.require(std::isfinite(adaptive_noise.min_scale) && adaptive_noise.min_scale > 0, "adaptive_noise.min_scale",
            "must be > 0 (got " + format_number(adaptive_noise.min_scale) + ")");
  p.require(std::isfinite(adaptive_noise.max_scale) && adaptive_noise.max_scale >= adaptive_noise.min_scale,
            "adaptive_noise.max_scale", "must be finite and >= min_scale (got " + format_number(adaptive_noise.max_scale) + ")");
  p.require(std::isfinite(error_correlation.fraction) && error_correlation.fraction >= 0 && error_correlation.fraction <= 0.9,
            "error_correlation.fraction", "must be in [0, 0.9] (got " + format_number(error_correlation.fraction) + ")");
  p.require(error_correlation.frames_per_sequence >= 0 && error_correlation.frames_per_sequence != 1,
            "error_correlation.frames_per_sequence",
            "must be 0 (all) or >= 2: the within-sequence spread needs two frames (got " +
                std::to_string(error_correlation.frames_per_sequence) + ")");
  p.require(std::isfinite(error_correlation.time_s) && error_correlation.time_s > 0, "error_correlation.time_s",
            "must be > 0 (got " + format_number(error_correlation.time_s) + ")");
  const auto& cc = coverage_calibration;
  p.require(std::isfinite(cc.scale) && cc.scale > 0, "coverage_calibration.scale",
            "must be > 0 (got " + format_number(cc.scale) + ")");
  p.require(cc.frames_per_sequence >= 0, "coverage_calibration.frames_per_sequence",
            "must be >= 0 (0: all; got " + std::to_string(cc.frames_per_sequence) + ")");
  p.require(std::isfinite(cc.min_scale) && cc.min_scale > 0, "coverage_calibration.min_scale",
            "must be > 0 (got " + format_number(cc.min_scale) + ")");
  p.require(std::isfinite(cc.max_scale) && cc.max_scale >= cc.min_scale, "coverage_calibration.max_scale",
            "must be finite and >= min_scale (got " + format_number(cc.max_scale) + ")");
  return p.take();
}

namespace {
ConstantVelocityFilter::Options filter_options(const KalmanFusionOptions& o) {
  return {o.accel_sd_mps2,          o.initial_velocity_sd_mps,   o.gate_chi2,
          o.adaptive_noise.window,  o.adaptive_noise.min_scale,  o.adaptive_noise.max_scale,
          o.error_correlation.fraction, o.error_correlation.time_s};
}
}  // namespace

KalmanFusion::KalmanFusion(const EstimatorSpec& spec, KalmanFusionOptions options)
    : MemberFusion(spec.name, std::make_unique<Members>(Members::single(options.member, spec, "member"))),
      options_(std::move(options)), filter_(filter_options(options_)) {}

KalmanFusion::KalmanFusion(const KalmanFusion& other, std::unique_ptr<Members> member)
    : MemberFusion(other.name(), std::move(member)), options_(other.options_), filter_(filter_options(options_)) {}

Estimator& KalmanFusion::member() { return members()[0]; }

namespace {
// The frames a calibration pass needs of each sequence: 0 (all) when either wants all.
std::size_t frames_needed(const KalmanFusionOptions& o) {
  const auto ec = static_cast<std::size_t>(o.error_correlation.frames_per_sequence);
  const auto cc = static_cast<std::size_t>(o.coverage_calibration.frames_per_sequence);
  const bool rho = o.error_correlation.calibrate, cov = o.coverage_calibration.calibrate;
  if ((rho && ec == 0) || (cov && cc == 0)) return 0;
  return std::max(rho ? ec : 0, cov ? cc : 0);
}

constexpr std::size_t kMinCalibrationEstimates = 20;
}  // namespace

void KalmanFusion::fit(const LabelledSource& train) {
  MemberFusion::fit(train);
  auto& ec = options_.error_correlation;
  auto& cc = options_.coverage_calibration;
  if (!ec.calibrate && !cc.calibrate) return;
  const std::vector<RecordedSequence> record = record_sequences(member(), train, frames_needed(options_));
  const std::string& label = thread_work_label();  // "protocol/estimator: " inside the bench
  const std::string who = label.empty() ? name() + ": " : label;
  if (ec.calibrate) {
    ec.fraction = persistent_error_fraction(record, static_cast<std::size_t>(ec.frames_per_sequence));
    spdlog::info("{}the member's persistent error fraction, measured on the training sequences: {:.3f}", who, ec.fraction);
  }
  filter_ = ConstantVelocityFilter(filter_options(options_));
  if (cc.calibrate) {
    cc.scale = 1.0;  // the filter's own covariance while it is measured
    cc.scale = measure_coverage_scale(record);
    spdlog::info("{}the covariance scale that covers 95 % of the training sequences' estimates: {:.3g}", who, cc.scale);
  }
  reset();
}

double KalmanFusion::measure_coverage_scale(const std::vector<RecordedSequence>& sequences) {
  const auto& cc = options_.coverage_calibration;
  std::vector<double> d2;
  for (const auto& seq : sequences) {
    reset();
    const std::size_t n = cc.frames_per_sequence > 0 ? std::min(seq.size(), static_cast<std::size_t>(cc.frames_per_sequence))
                                                     : seq.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Estimate e = track(seq[k].t_s, seq[k].available, seq[k].estimate);
      if (!e.valid) continue;
      const Eigen::Vector2d r = e.position_world_m - seq[k].truth_m;
      d2.push_back(r.dot(e.covariance_m2.ldlt().solve(r)));
    }
  }
  reset();
  if (d2.size() < kMinCalibrationEstimates) {
    spdlog::warn("{}: {} filtered training estimates are too few to calibrate the covariance; its scale stays 1", name(),
                 d2.size());
    return 1.0;
  }
  return std::clamp(scale_to_cover(std::move(d2)), cc.min_scale, cc.max_scale);
}

void KalmanFusion::reset() {
  MemberFusion::reset();
  filter_.reset();
  started_ = false;
  valid_until_s_ = -1.0;
  rejections_ = 0;
  fed_ = Modalities();
  direction_ = {1.0 / 3, 1.0 / 3, 1.0 / 3};
}

std::unique_ptr<Estimator> KalmanFusion::clone() const {
  auto m = clone_members();
  return m ? std::unique_ptr<Estimator>(new KalmanFusion(*this, std::move(m))) : nullptr;
}

YAML::Node KalmanFusion::fitted_config(const std::string& dir) const {
  KalmanFusionOptions o = options_;  // fraction and scale: the values in use
  o.error_correlation.calibrate = false;
  o.coverage_calibration.calibrate = false;
  return fitted_strategy("kalman", config::to_yaml(o), "member", true, dir);
}

double KalmanFusion::timeout_after(Modalities m) const {
  double t = 0.0;
  if (m.contains(Modality::kCamera)) t = std::max(t, options_.timeouts.camera_s);
  if (m.contains(Modality::kAcoustic)) t = std::max(t, options_.timeouts.acoustic_s);
  if (m.contains(Modality::kPressure)) t = std::max(t, options_.timeouts.pressure_s);
  return t;
}

// Feeds one valid member estimate to the filter; false when it was gated out.
bool KalmanFusion::accept(double t_s, Modalities available, const Estimate& m) {
  if (!filter_.initialized()) {
    filter_.initialize(t_s, m.position_world_m, m.covariance_m2);
  } else if (!filter_.update(m.position_world_m, m.covariance_m2)) {
    if (++rejections_ < options_.max_rejections) return false;
    filter_.initialize(t_s, m.position_world_m, m.covariance_m2);  // the track was lost: restart
  }
  rejections_ = 0;
  // The modalities that fed this update: those the member's estimate came from (filled by
  // Estimator::estimate); all the observation carried for a member that reads none it declares.
  fed_ = m.modalities.empty() ? available : m.modalities;
  valid_until_s_ = t_s + timeout_after(fed_);
  // Direction: a forward filter step, the member's probabilities as the likelihood.
  for (std::size_t k = 0; k < 3; ++k) direction_[k] *= std::max(1e-9, m.direction_prob[k]);
  const double sum = direction_[0] + direction_[1] + direction_[2];
  for (auto& v : direction_) v /= sum;
  return true;
}

Estimate KalmanFusion::output(const Estimate& m) const {
  Estimate e;
  e.valid = true;
  e.position_world_m = filter_.position_m();
  e.covariance_m2 = options_.coverage_calibration.scale * filter_.position_covariance_m2();
  e.direction_prob = direction_;
  e.d = expected_d(direction_);
  e.heading_rad = m.valid ? m.heading_rad : std::nullopt;
  e.modalities = fed_;
  return e;
}

Estimate KalmanFusion::fuse(const Observation& obs) {
  if (!std::isfinite(obs.t_s)) return Estimate::invalid("observation time is not finite", InvalidReason::kBadInput);
  if (started_ && obs.t_s < last_t_s_) {
    reset();
    return Estimate::invalid("observation time went backwards; the filter restarts", InvalidReason::kBadInput);
  }
  started_ = true;
  last_t_s_ = obs.t_s;
  const Estimate m = members().estimate(0, obs);
  Estimate e = track(obs.t_s, obs.available(), m);
  if (e.valid) e.timings.stages_ms.emplace_back(member().name(), m.timings.total_ms);
  return e;
}

Estimate KalmanFusion::track(double t_s, Modalities available, const Estimate& m) {
  // Direction prediction: the action may change between steps.
  const double stay = options_.direction_stay, move = (1.0 - stay) / 2.0;
  const auto d = direction_;
  for (std::size_t k = 0; k < 3; ++k) direction_[k] = stay * d[k] + move * (d[(k + 1) % 3] + d[(k + 2) % 3]);

  filter_.predict(t_s);
  const bool usable = m.valid && is_finite_spd(m.covariance_m2) && m.position_world_m.allFinite();
  if (usable) accept(t_s, available, m);
  if (!filter_.initialized())
    return Estimate::invalid("no valid measurement yet (" + member().name() + ": " + m.invalid_reason + ")",
                             m.internal_error() ? InvalidReason::kInternalError : InvalidReason::kNotReady);
  if (t_s > valid_until_s_ + 1e-9) {
    return Estimate::invalid("timeout: no accepted update for " + format_number(t_s - (valid_until_s_)) +
                             " s past the modality timeout (" + member().name() + ": " +
                             (m.valid ? std::string("gated out") : m.invalid_reason) + ")",
                             m.internal_error() ? InvalidReason::kInternalError : InvalidReason::kNotReady);
  }
  return output(m);
}

void register_kalman_fusion(EstimatorRegistry& registry) {
  registry.add("kalman", "constant-velocity Kalman filter over a member, with per-modality timeouts",
               [](const EstimatorSpec& spec) -> std::unique_ptr<Estimator> {
                 auto o = config::load<KalmanFusionOptions>(spec.options, spec.source, spec.path);
                 return std::make_unique<KalmanFusion>(spec, std::move(o));
               },
               [] { return config::to_yaml(KalmanFusionOptions{}); });
}

}  // namespace trifuse::fusion
