// Simulated datasets on disk: the one place where a simulator run becomes a dataset directory
// (the data layer's format, the simulator's cases). The `simulate` command, the benchmarks and
// the harness's "simulate the dataset named in the config" all go through it.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "trifuse/data/dataset_header.hpp"
#include "trifuse/sim/simulator.hpp"

namespace trifuse::eval {

/// The resolved config as a dataset records it: everything that shapes the data, without
/// `threads` (which does not change a byte).
YAML::Node generator_config(const sim::SimConfig& config);

/// The dataset header of a simulation: seed, generator config, the rig with the camera
/// intrinsics at the rendered size, the image encoding and the case ids.
data::DatasetHeader dataset_header(const sim::Simulator& simulator);

struct SimulateDatasetOptions {
  bool overwrite = false;  ///< replace an existing non-empty `dir` (once the new one is complete)
  int threads = 0;         ///< worker threads (0: the config's `threads`, then all cores)
};

/// Simulates every case into the dataset directory `dir`. Writes into `dir.partial` beside it
/// and swaps it in at the end, so an existing dataset survives any failure. Throws DataError
/// when `dir` exists and is not empty and `overwrite` is false.
void simulate_dataset(const sim::Simulator& simulator, const std::string& dir, const SimulateDatasetOptions& options = {},
                      const sim::Simulator::Progress& progress = {});

}  // namespace trifuse::eval
