// EstimateMemo: estimates already made on an observation, by the key of the fitted estimator
// that made them (FitMemo's key: configuration and training data). In the harness, a pipeline's
// member that FitMemo cloned from an estimator of the list takes that estimator's estimate of the
// same observation instead of computing it again: the same configuration, fitted on the same
// data, reset at the same case start and fed every frame of the case in the same order gives the
// same estimate, so the main job runs stereo once per frame, not once per pipeline.
//
// An observation is identified by its source (the case) and its time. The member's latency is
// kept honest: the recalled estimate's total_ms is charged to the pipeline
// (EstimateTimings::recalled_ms). Thread-safe.
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>

#include "trifuse/core/estimate.hpp"
#include "trifuse/core/observation.hpp"

namespace trifuse {

class EstimateMemo {
 public:
  /// Keeps `estimate`, made by the estimator fitted under `key`, of `obs`.
  void record(const std::string& key, const Observation& obs, const Estimate& estimate);
  /// The estimate recorded under `key` for `obs`, if any.
  std::optional<Estimate> find(const std::string& key, const Observation& obs) const;
  /// How many estimates were recalled by find().
  long recalled() const;

 private:
  using Id = std::tuple<std::string, std::string, double>;  // key, source, time
  mutable std::mutex mutex_;
  std::map<Id, Estimate> made_;
  mutable long recalled_ = 0;
};

}  // namespace trifuse
