#include "trifuse/core/estimator.hpp"

#include <chrono>
#include <exception>

namespace trifuse {

Estimate Estimator::estimate(const Observation& obs) {
  const auto start = std::chrono::steady_clock::now();
  Estimate e;
  const Modalities need = required();
  const Modalities have = obs.available();
  if (!have.contains_all(need)) {
    std::string missing;
    for (Modality m : {Modality::kCamera, Modality::kAcoustic, Modality::kPressure})
      if (need.contains(m) && !have.contains(m)) missing += (missing.empty() ? "" : ", ") + std::string(to_string(m));
    e = Estimate::invalid("missing modality: " + missing);
  } else {
    try {
      e = estimate_impl(obs);
      if (!e.valid && e.invalid_reason.empty()) e.invalid_reason = "estimator gave no reason";
    } catch (const std::exception& ex) {
      e = Estimate::invalid(std::string("estimator failed: ") + ex.what());
    } catch (...) {
      e = Estimate::invalid("estimator failed with an unknown exception");
    }
  }
  e.timings.total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return e;
}

}  // namespace trifuse
