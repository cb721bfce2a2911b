// Estimator: the one interface behind which every localization method sits (geometric, learned,
// and fusion strategies over other estimators), so the harness treats them all alike.
#pragma once

#include <memory>
#include <string>

#include "trifuse/core/estimate.hpp"
#include "trifuse/core/labelled_source.hpp"
#include "trifuse/core/modality.hpp"
#include "trifuse/core/observation.hpp"

namespace trifuse {

/// Base class of every estimator.
///
/// The base class owns the contract: estimate() checks that the required modalities are
/// present, calls estimate_impl(), turns any exception into an invalid estimate with the reason,
/// and fills the timing. Concrete estimators implement estimate_impl() and may assume their
/// required modalities are present (a part may still be degraded: NaN ranges, a black image).
class Estimator {
 public:
  virtual ~Estimator() = default;

  /// Name given in the experiment config (defaults to the type name).
  virtual std::string name() const = 0;
  /// The modalities without which this estimator cannot say anything.
  virtual Modalities required() const = 0;

  /// Estimates the leader's state. Never throws: a missing or broken sensor gives an invalid
  /// estimate with a reason.
  Estimate estimate(const Observation& obs);

  /// Learns or calibrates from training data; the default does nothing.
  virtual void fit(const LabelledSource& /*train*/) {}
  /// The modalities fit() reads from its training observations (the harness leaves the others,
  /// images above all, out of the training pass). Defaults to required().
  virtual Modalities fit_modalities() const { return required(); }
  /// An independent copy with the same options and fitted state, for another worker thread;
  /// nullptr when the estimator cannot be copied (the harness then builds and fits a new one).
  virtual std::unique_ptr<Estimator> clone() const { return nullptr; }
  /// The pressure window estimate() and fit() expect (the harness asks the data layer for it);
  /// the default is the paper's 64 samples 0.5 s apart.
  virtual PressureWindowShape pressure_window() const { return {}; }
  /// Forgets any temporal state (filters, tracks) before a new sequence.
  virtual void reset() {}

 protected:
  virtual Estimate estimate_impl(const Observation& obs) = 0;
};

}  // namespace trifuse
