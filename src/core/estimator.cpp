#include "trifuse/core/estimator.hpp"

#include <chrono>
#include <cmath>
#include <exception>

#include <spdlog/spdlog.h>

namespace trifuse {

namespace {

Estimate internal_error(const Estimator& estimator, const Observation& obs, const std::string& what) {
  spdlog::warn("estimator {}: internal error at t = {} s of {}: {}", estimator.name(), obs.t_s,
               obs.source.empty() ? "an observation" : obs.source, what);
  return Estimate::invalid("estimator failed: " + what, InvalidReason::kInternalError);
}

}  // namespace

Estimate Estimator::estimate(const Observation& obs) {
  const auto start = std::chrono::steady_clock::now();
  Estimate e;
  const Modalities need = required();
  const Modalities have = obs.available();
  if (!std::isfinite(obs.t_s)) {
    e = Estimate::invalid("observation time is not finite", InvalidReason::kBadInput);
  } else if (!have.contains_all(need)) {
    std::string missing;
    for (Modality m : {Modality::kCamera, Modality::kAcoustic, Modality::kPressure})
      if (need.contains(m) && !have.contains(m)) missing += (missing.empty() ? "" : ", ") + std::string(to_string(m));
    e = Estimate::invalid("missing modality: " + missing, InvalidReason::kMissingModality);
  } else {
    try {
      e = estimate_impl(obs);
      if (e.valid) {
        e.reason = InvalidReason::kNone;
        if (e.modalities.empty()) e.modalities = (need | fit_modalities()) & have;
      } else {
        if (e.reason == InvalidReason::kNone) e.reason = InvalidReason::kNotDetected;
        if (e.invalid_reason.empty()) e.invalid_reason = "estimator gave no reason";
        e.modalities = Modalities();
      }
    } catch (const std::exception& ex) {
      e = internal_error(*this, obs, ex.what());
    } catch (...) {
      e = internal_error(*this, obs, "an unknown exception");
    }
  }
  e.timings.total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() +
      e.timings.recalled_ms;
  return e;
}

YAML::Node Estimator::fitted_config(const std::string& /*dir*/) const { return YAML::Node(); }

}  // namespace trifuse
