// The body of checkpoint_fuzzer (fuzz/checkpoint_fuzzer.cpp), kept apart from fuzz_targets.hpp
// because it needs the learned layer (LibTorch): tests/learned/checkpoint_fuzz_regression_test.cpp
// replays the seeds and every found input through this same function on the normal build.
//
// The input is a whole checkpoint file. It goes through the two public ways in:
// `trifuse info --checkpoint` (checkpoint_summary_json) and a learned_net that loads it
// (`checkpoint:` in an experiment), then estimates one observation. Findings: a crash, UB, an
// escaping non-trifuse exception, an error that does not name the file, a summary that is not
// JSON, an internal error, or a valid estimate that is not finite.
#pragma once

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_support.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/learned/learned_estimator.hpp"

#ifndef TRIFUSE_FUZZ_CHECKPOINT_MODEL
#define TRIFUSE_FUZZ_CHECKPOINT_MODEL TRIFUSE_SOURCE_DIR "/fuzz/checkpoint_model.yaml"
#endif

namespace trifuse::fuzz {

/// An observation the fuzz model reads whole: a 64x48 pair, 4 ranges, 9 ports x 16 samples.
inline Observation checkpoint_probe_observation() {
  Observation o;
  o.source = "fuzz";
  o.t_s = 1.0;
  StereoImages s;
  s.left = cv::Mat(48, 64, CV_8UC3);
  cv::randu(s.left, 0, 256);
  s.right = s.left.clone();
  o.stereo = s;
  RangeReadings r;
  r.range_m = Eigen::Vector4d(0.9, 1.0, 1.1, std::nan(""));
  r.age_s = Eigen::VectorXd::Zero(4);
  o.ranges = r;
  PressureWindow p;
  p.p_rel_pa = Eigen::MatrixXd(9, 16);  // a varying wake (a constant port reads as stuck)
  for (int i = 0; i < 9; ++i)
    for (int k = 0; k < 16; ++k) p.p_rel_pa(i, k) = 12.0 + 3.0 * std::sin(0.7 * k + i);
  p.period_s = 0.5;
  o.pressure = p;
  return o;
}

inline void checkpoint(const std::string& bytes) {
  const std::string path = scratch_dataset() + "/checkpoint.pt";
  write_bytes(path, bytes);
  try {
    const std::string summary = learned::checkpoint_summary_json(path);
    if (!nlohmann::json::accept(summary)) finding("the checkpoint summary is not JSON:\n" + summary.substr(0, 400));
  } catch (const Error& e) {
    require_names(e, {path});
    return;
  }
  learned::LearnedEstimatorOptions options;
  options.model = TRIFUSE_FUZZ_CHECKPOINT_MODEL;
  options.checkpoint = path;
  try {
    learned::LearnedEstimator net("fuzz", options, SensorRig::paper_default(), "checkpoint_fuzzer");
    const Estimate e = net.estimate(checkpoint_probe_observation());
    if (e.reason == InvalidReason::kInternalError) finding("internal error: " + e.invalid_reason);
    if (e.valid && (!e.position_world_m.allFinite() || !is_finite_spd(e.covariance_m2)))
      finding("a valid estimate that is not finite");
  } catch (const Error& e) {
    require_names(e, {path, TRIFUSE_FUZZ_CHECKPOINT_MODEL});
  }
}

}  // namespace trifuse::fuzz
