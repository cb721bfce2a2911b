// LabelledSource: a stream of observations with their ground truth, the training data that
// Estimator::fit consumes. The data layer's readers implement it; estimators never see files.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "trifuse/core/ground_truth.hpp"
#include "trifuse/core/observation.hpp"

namespace trifuse {

/// Observations paired with the truth, visited one at a time (images are never all in memory).
class LabelledSource {
 public:
  using Visitor = std::function<void(const Observation&, const GroundTruth&)>;
  virtual ~LabelledSource() = default;
  /// Number of observations for_each will visit.
  virtual std::size_t size() const = 0;
  /// Visits every observation in a fixed order.
  virtual void for_each(const Visitor& visit) const = 0;
  /// A string that names what for_each delivers (the data, the observations chosen, how they
  /// are assembled), so that results computed from it may be cached; "" when unknown.
  virtual std::string content_key() const { return ""; }
};

}  // namespace trifuse
