// What trifuse bench and trifuse train share: a dataset opened once, the observation options an
// estimator asks for, and fitting an estimator on a split's training frames. Private to src/eval.
#pragma once

#include <memory>
#include <vector>

#include "trifuse/core/estimator.hpp"
#include "trifuse/core/fit_memo.hpp"
#include "trifuse/data/case_reader.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/data/observation_options.hpp"
#include "trifuse/eval/bench.hpp"
#include "trifuse/eval/case_noise.hpp"
#include "trifuse/eval/experiment_config.hpp"
#include "trifuse/eval/protocol.hpp"

namespace trifuse::eval {

/// A dataset opened once: its reader, every case, and eval's noise measurements of each case.
struct OpenDataset {
  std::unique_ptr<data::DatasetReader> reader;
  std::vector<data::CaseReader> cases;
  std::vector<CaseNoise> noise;
};

OpenDataset open_dataset(const std::string& dir, const EvalOptions& eval);

/// One protocol's data as trifuse train and trifuse fit see it: the dataset fitted on, the one
/// tested on (the same unless the protocol crosses datasets) and the split between them.
struct ProtocolData {
  std::string dataset;  ///< the fitted dataset's name in the experiment
  OpenDataset fitted;
  OpenDataset crossed;  ///< the test dataset of a cross-dataset protocol (no reader otherwise)
  Split split;
  const OpenDataset& tested() const { return crossed.reader ? crossed : fitted; }
};

/// Opens (simulating a missing one with `threads`, 0: every core) and splits the data of `spec`
/// as trifuse bench does.
ProtocolData open_protocol(const ExperimentConfig& cfg, const ProtocolSpec& spec, int threads);

/// What the data layer assembles for `e`: its pressure window, and only the modalities `m`.
data::ObservationOptions observation_options(const Estimator& e, Modalities m);

/// Fits `e` on the training frames of `split`, reporting the first pass to `progress`.
void fit_one(Estimator& e, const OpenDataset& d, const Split& split, const BenchProgress& progress);
/// The same through `memo`: `e` (built from `node`) may be replaced by a clone of an estimator
/// fitted under the same configuration on the same data. Returns the memo's key of the fit.
std::string fit_one(std::unique_ptr<Estimator>& e, const YAML::Node& node, FitMemo& memo, const OpenDataset& d,
             const Split& split, const BenchProgress& progress);

}  // namespace trifuse::eval
