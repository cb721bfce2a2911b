// FitMemo: estimators already fitted, by (configuration, training data). A fusion pipeline's
// member configured exactly like an estimator fitted before on the same data gets a clone of
// that one instead of fitting again; the harness shares one memo across a protocol's estimators,
// so the main job fits each classical member once, not once per pipeline.
//
// The key is the estimator's YAML node (its content: style, key order and anchors aside) and the
// training source's content_key(): equal nodes build equal estimators (same registry, rig and
// config file), and equal content keys deliver equal data, so the clone is the estimator
// fitting would have made. A source without a
// content key, or an estimator that cannot clone, is simply fitted.
//
// Threads: fit() may be called from several threads, and from inside a fit (a pipeline fitted
// through the memo fits its members through it): the lock is never held while fitting. A fit
// whose key is being fitted on another thread waits for that fit and takes a clone of it, so
// fits side by side never fit one configuration twice. That wait cannot deadlock: a thread
// waits for a key only while each key it is fitting encloses that one's configuration (a
// pipeline around its member), and nesting has no cycles.
#pragma once

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "trifuse/core/estimate_memo.hpp"
#include "trifuse/core/estimator.hpp"
#include "trifuse/core/labelled_source.hpp"

namespace trifuse {

class FitMemo {
 public:
  /// Fits `estimator` (built from `node`) on `train`, or replaces it by a clone of the estimator
  /// fitted under the same key before. Returns that key; empty when the source has no content
  /// key (the estimator was simply fitted).
  std::string fit(std::unique_ptr<Estimator>& estimator, const YAML::Node& node, const LabelledSource& train);
  /// How many fits were answered from the memo.
  int reused() const;
  /// The estimates made by the estimators fitted here, for members that share them.
  EstimateMemo& estimates() { return estimates_; }

 private:
  mutable std::mutex mutex_;
  std::condition_variable finished_;
  std::set<std::string> in_flight_;  ///< keys being fitted now
  std::map<std::string, std::unique_ptr<Estimator>> fitted_;
  int reused_ = 0;
  EstimateMemo estimates_;

  /// Records the fit of `key` (nullptr: none to share) and wakes the fits waiting for it.
  void settle(const std::string& key, std::unique_ptr<Estimator> fitted);
};

}  // namespace trifuse
