// Condition: a named slice of the test set that metrics are reported on (docs/benchmark.md):
// all, near, far, a grid row (y070), visibility splits (beams>=3, in_view, out_of_view, wake,
// no_wake), range cuts (y<=1.9), the leader's action (dir=L, dir=S, dir=R, turned), and their
// conjunctions joined by '&' (near&wake).
#pragma once

#include <string>
#include <vector>

#include "trifuse/core/direction.hpp"

namespace trifuse::eval {

/// What a condition may look at: the truth and eval's visibility of one test observation.
struct ConditionInput {
  double truth_x_m = 0.0;
  double truth_y_m = 0.0;
  int beams_seeing = 0;
  double in_view = 0.0;
  double wake_ratio = 0.0;  ///< NaN when the observation had no pressure window
  Direction truth_direction = Direction::kStraight;  ///< the leader's action (L, S, R) in the truth
};

/// Thresholds the named visibility conditions use (EvalOptions).
struct ConditionThresholds {
  double in_view_min = 0.5;
  double wake_rms_ratio = 2.0;
};

class Condition {
 public:
  /// Parses `text`; throws ConfigError naming the bad term.
  static Condition parse(const std::string& text, ConditionThresholds thresholds = {});
  /// Empty when `text` parses, else what is wrong with it.
  static std::string check(const std::string& text);
  /// Expands the configured list: `rows` becomes one condition per distinct truth y (y070, ...).
  static std::vector<Condition> expand(const std::vector<std::string>& names, const std::vector<double>& row_ys_m,
                                       ConditionThresholds thresholds);

  const std::string& name() const { return name_; }
  bool matches(const ConditionInput& in) const;

 private:
  struct Term {
    enum Kind { kAll, kNear, kFar, kRow, kYLe, kYGe, kYLt, kYGt, kBeamsGe, kBeamsLe, kBeamsEq, kInViewGe,
                kOutOfView, kWake, kNoWake, kDirection, kTurned } kind;
    double value = 0.0;
  };
  static Term parse_term(const std::string& term, ConditionThresholds t);
  std::string name_;
  std::vector<Term> terms_;
};

/// The row condition name of a grid y: 0.7 -> "y070", 3.1 -> "y310".
std::string row_name(double y_m);

}  // namespace trifuse::eval
