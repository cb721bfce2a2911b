// ObservationOptions: how a dataset case's raw series become Observations.
#pragma once

#include <vector>

#include "trifuse/core/problem.hpp"

namespace trifuse::data {

/// How CaseReader::observation assembles one Observation from a case's streams.
struct ObservationOptions {
  int pressure_window_samples = 64;  ///< columns of the pressure window
  double pressure_period_s = 0.5;    ///< time between window columns
  double max_range_age_s = 0.5;      ///< pings older than this count as no reading
  int range_history_pings = 2;      ///< pings before the latest delivered per ranger (RangeReadings::previous_*)
  bool load_images = true;           ///< false: leave stereo absent (cheap numeric-only pass)
  bool camera = true;                ///< include the stereo pair
  bool acoustic = true;              ///< include the ranges
  bool pressure = true;              ///< include the pressure window

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("pressure_window_samples", pressure_window_samples, "columns of the relative-pressure window");
    v("pressure_period_s", pressure_period_s, "time between pressure window columns [s]");
    v("max_range_age_s", max_range_age_s, "a ping older than this at the frame time is no reading [s]");
    v("range_history_pings", range_history_pings, "pings before the latest delivered per ranger (0: the latest only)");
    v("load_images", load_images, "decode the stereo pair (false: numeric streams only)");
    v("camera", camera, "include the camera modality");
    v("acoustic", acoustic, "include the acoustic modality");
    v("pressure", pressure, "include the pressure modality");
  }
};

}  // namespace trifuse::data
