// Estimator: the one interface behind which every localization method sits (geometric, learned,
// and fusion strategies over other estimators), so the harness treats them all alike.
#pragma once

#include <memory>
#include <string>

#include <yaml-cpp/yaml.h>

#include "trifuse/core/estimate.hpp"
#include "trifuse/core/labelled_source.hpp"
#include "trifuse/core/modality.hpp"
#include "trifuse/core/observation.hpp"

namespace trifuse {

/// Base class of every estimator.
///
/// The base class owns the contract: estimate() checks that the observation time is finite and
/// the required modalities are present, calls estimate_impl(), turns any exception into an
/// invalid estimate coded InvalidReason::kInternalError (and logs it at warn: it is a bug, never
/// a sensor fault), and fills the timing. Concrete estimators implement estimate_impl() and may
/// assume a finite time and their required modalities present; a part may still be degraded
/// (NaN ranges, a black image: kNotDetected at most) or broken (infinite values, wrong image
/// size or type, sensor counts that do not match the rig: kBadInput), and estimate_impl must
/// say so with Estimate::invalid(reason, code) rather than throw.
///
/// Time. A stateless estimator (every geometric one) judges each observation on its own: the
/// order of calls, and a time that goes backwards, change nothing. A stateful one (the Kalman
/// fusion) requires non-decreasing times within a sequence: an observation earlier than the
/// last gives an invalid estimate coded kBadInput, and the estimator restarts as after reset(),
/// so the next observation begins a new track. Equal times are allowed.
///
/// Threads. An instance is not thread-safe: estimate(), fit() and reset() may change it (caches,
/// filters), so one thread uses one instance at a time. Instances share nothing mutable, so
/// clone()d copies may run concurrently, each on its own thread, and give the same estimates as
/// the original would in sequence (tests/eval/estimator_threads_test.cpp checks every
/// registered type).
class Estimator {
 public:
  virtual ~Estimator() = default;

  /// Name given in the experiment config (defaults to the type name).
  virtual std::string name() const = 0;
  /// The modalities without which this estimator cannot say anything.
  virtual Modalities required() const = 0;

  /// Estimates the leader's state. Never throws: a missing or broken sensor gives an invalid
  /// estimate with a reason and its code.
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
  /// This estimator as it stands (fitted or not) as an estimator config: the mapping
  /// {type, name, ...options} that EstimatorRegistry::create builds into an estimator giving the
  /// same estimates, whose fit() keeps what this one learned (`trifuse fit` saves it; vehicle
  /// software loads it instead of fitting). Files the options name (a network's weights) are
  /// written into `dir`, and named relative to a config saved there. A null node (the default)
  /// means this estimator cannot be saved so: build it from its config and fit it again.
  virtual YAML::Node fitted_config(const std::string& dir) const;

 protected:
  virtual Estimate estimate_impl(const Observation& obs) = 0;
};

}  // namespace trifuse
