// Fault: a sensor failure injected at configured times, for robustness tests (the `faults`
// variant). The simulator applies faults to what it writes; the models never see them.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "trifuse/core/problem.hpp"

namespace trifuse::sim {

enum class FaultKind {
  kDeadRanger,         ///< ranger `sensor` hears nothing (NaN)
  kCameraBlack,        ///< both images black (sensor noise only)
  kCameraFrozen,       ///< both images repeat the last good frame
  kPressureStuck,      ///< port `sensor` keeps the value it had when the fault began
  kPressureSaturated,  ///< port `sensor` reads its full-scale value
};

/// One injected fault.
struct Fault {
  FaultKind kind = FaultKind::kDeadRanger;
  int sensor = 0;  ///< ranger or port index (rig order); ignored by camera faults
  double start_s = 0.0;
  double end_s = std::numeric_limits<double>::infinity();
  /// Case ids the fault applies to; empty = every case.
  std::vector<std::string> cases;

  bool active(double t_s) const { return t_s >= start_s && t_s < end_s; }
  bool applies_to(const std::string& case_id) const;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("kind", kind, "dead_ranger | camera_black | camera_frozen | pressure_stuck | pressure_saturated");
    v("sensor", sensor, "ranger or port index in rig order");
    v("start_s", start_s, "when the fault begins (case time)");
    v("end_s", end_s, "when it ends (.inf: never)");
    v("cases", cases, "case ids it applies to (empty: all)");
  }
};

}  // namespace trifuse::sim

namespace trifuse::config {
template <class E>
struct EnumNames;
template <>
struct EnumNames<trifuse::sim::FaultKind> {
  static std::vector<std::pair<trifuse::sim::FaultKind, const char*>> items() {
    using K = trifuse::sim::FaultKind;
    return {{K::kDeadRanger, "dead_ranger"},
            {K::kCameraBlack, "camera_black"},
            {K::kCameraFrozen, "camera_frozen"},
            {K::kPressureStuck, "pressure_stuck"},
            {K::kPressureSaturated, "pressure_saturated"}};
  }
};
}  // namespace trifuse::config
