// Simulator: runs the case plan of a SimConfig through the camera, ranger and pressure models
// and hands every sample to a CaseSink (the data layer's writer, or anything else). Cases run
// in parallel; each draws only from its own random streams, so the output does not depend on
// the number of threads or the order in which cases finish.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "trifuse/core/case_sink.hpp"
#include "trifuse/sim/case_plan.hpp"
#include "trifuse/sim/head_motion.hpp"
#include "trifuse/sim/sim_config.hpp"

namespace trifuse::sim {

class Simulator {
 public:
  /// Throws ConfigError when the config is invalid.
  explicit Simulator(SimConfig config);

  const SimConfig& config() const { return config_; }
  /// The cases this config produces, in dataset order.
  const std::vector<CaseSpec>& cases() const { return cases_; }

  /// The header of a case: id, truth, environment (water, temperature, current, faults, ...).
  CaseHeader header(const CaseSpec& spec) const;
  /// The head's motion in a case: the one pose over time that every sensor of the case sees.
  HeadMotion head_motion(const CaseSpec& spec) const;

  /// Simulates one case into `sink` and commits it.
  void run_case(const CaseSpec& spec, CaseSink& sink) const;

  using SinkFactory = std::function<std::unique_ptr<CaseSink>(const CaseHeader&)>;
  using Progress = std::function<void(std::size_t done, std::size_t total)>;
  /// Simulates every case on `threads` workers (0 = config.threads, then all cores).
  /// The first exception of any worker is rethrown once all workers stopped.
  void run(const SinkFactory& make_sink, const Progress& progress = {}, int threads = 0) const;

  /// Times of one case's streams [s].
  double run_start_s() const { return config_.timeline.still_water_s; }
  double camera_start_s() const { return run_start_s() + config_.timeline.camera_start_after_run_s; }
  double end_s() const;

 private:
  SimConfig config_;
  std::vector<CaseSpec> cases_;
};

}  // namespace trifuse::sim
