// ExperimentConfig: what `trifuse bench EXPERIMENT.yaml` runs: the datasets (simulated on demand
// or on disk), the protocols that split them, the conditions that slice the results, and the
// estimators, each built through the registry by its `type:`. See docs/benchmark.md.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "trifuse/core/problem.hpp"
#include "trifuse/eval/visibility.hpp"

namespace trifuse::eval {

/// One dataset of an experiment: a simulator config to run (cached by content hash) or a
/// directory that already holds a dataset. Relative paths are relative to the experiment file.
struct DatasetSpec {
  std::string simulate;          ///< configs/sim/*.yaml to simulate
  std::vector<std::string> set;  ///< overrides for that config ("dotted.key=value")
  std::string dir;               ///< an existing dataset directory instead

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("simulate", simulate, "simulator config to run (relative to the experiment file)");
    v("set", set, "overrides for the simulator config, dotted.key=value");
    v("dir", dir, "an existing dataset directory (instead of simulate)");
  }
};

/// How a protocol splits a dataset into training and test observations.
struct ProtocolSpec {
  /// paper | unseen_locations | field (the paper's split on river data) | offgrid | pool_to_river |
  /// trajectory (fit on `dataset`, test on `test_dataset`) | faults (the paper's split; the test
  /// frames come from `test_dataset`, the same cases with faults injected). A cross-dataset
  /// protocol whose two datasets are one (offgrid, pool_to_river, trajectory) tests the held-out
  /// locations and fits on the others: moving leaders trained on other moving leaders.
  std::string type = "paper";
  std::string name;             ///< name in the results; default paper, paper_blocked, or the type
  std::string dataset;          ///< key of `datasets` fitted on; may be empty when there is only one
  std::string test_dataset;     ///< cross-dataset types: key of the dataset tested on
  std::string split = "random";  ///< paper: random (the paper's) or blocked
  double train_fraction = 0.75;  ///< paper: share of each case's frames used for training
  double guard_s = 32.0;         ///< blocked: gap between the last training and the first test window
  int holdout_period = 3;        ///< unseen_locations: test locations have (ix + iy) % period == phase
  int holdout_phase = 0;
  int max_test_frames_per_case = 0;  ///< 0: every test frame; else an even subsample (quick runs)
  /// offgrid, pool_to_river, trajectory: which cases of the test dataset are tested: `all`, or
  /// `held_out`, the locations unseen_locations holds out (holdout_period, holdout_phase), so a
  /// network trained on offgrid data is scored on the very cases unseen_locations scores.
  /// Required when `dataset` and `test_dataset` are one: the other locations are then fitted on.
  std::string test_locations = "all";

  /// The name results carry.
  std::string result_name() const;
  /// True for the types that fit on one dataset and test on another.
  bool cross_dataset() const;
  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("type", type, "paper | unseen_locations | field | offgrid | pool_to_river | trajectory | faults");
    v("name", name, "name in metrics.json (default from type and split)");
    v("dataset", dataset, "which dataset of `datasets` is fitted on (optional when there is one)");
    v("test_dataset", test_dataset, "offgrid, pool_to_river, trajectory, faults: the dataset tested on");
    v("split", split, "paper: random (the paper's, frames drawn per case) | blocked (one test block per case)");
    v("train_fraction", train_fraction, "paper: share of each case's frames for training");
    v("guard_s", guard_s, "blocked: seconds between the last training window's end and the first test window's start");
    v("holdout_period", holdout_period, "unseen_locations: every period-th location on a diagonal pattern is held out");
    v("holdout_phase", holdout_phase, "unseen_locations: which diagonal (0 .. period-1)");
    v("max_test_frames_per_case", max_test_frames_per_case, "0 = all; else an even subsample of each case's test frames");
    v("test_locations", test_locations,
      "offgrid, pool_to_river, trajectory: all | held_out (the locations unseen_locations holds out; "
      "required when dataset and test_dataset are one, whose other locations are then fitted on)");
  }
};

/// What eval may compute from the truth (never shown to an estimator).
struct EvalOptions {
  TargetEnvelope envelope;
  double in_view_min = 0.5;       ///< condition `in_view`: at least this share of the envelope in the image
  double wake_rms_ratio = 2.0;    ///< `wake`: window RMS / still-water SD at the strongest port
  double range_noise_window_m = 0.05;  ///< CRLB: a ranger's echoes within this of their median measure its noise
  int latency_threads = 1;        ///< threads an estimator may use inside one estimate() (its thread budget)
  /// A pipeline's member configured and fitted like an estimator of the list takes that
  /// estimator's estimate of the same observation instead of computing it again (EstimateMemo);
  /// its time is still charged to the pipeline's latency.
  bool share_member_estimates = true;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("envelope", envelope, "the target envelope beams_seeing and in_view are computed on");
    v("in_view_min", in_view_min, "in_view condition: share of the envelope inside the left image");
    v("wake_rms_ratio", wake_rms_ratio, "wake condition: RMS of the window over the still-water SD, strongest port");
    v("range_noise_window_m", range_noise_window_m, "CRLB: echoes within this of a ranger's median measure its noise");
    v("latency_threads", latency_threads, "threads an estimator may use inside one estimate()");
    v("share_member_estimates", share_member_estimates,
      "pipeline members configured and fitted like a listed estimator reuse its estimates (latency still counted)");
  }
};

/// What report.md adds for experiments with several seeds of the same estimator.
struct ReportOptions {
  /// Chains of estimator names (seed suffix `_sN` dropped) expected in order of position RMSE,
  /// best first, e.g. [[trimodal_net, optical_acoustic_net, optical_net]]; report.md judges each
  /// step against the spread over seeds.
  std::vector<std::vector<std::string>> orderings;
  std::string ordering_condition = "near";  ///< the condition whose RMSE the orderings compare
  /// What the experiment's author knows of its results (e.g. why an expected ordering does not
  /// hold, with the numbers that show it); report.md prints them after the orderings.
  std::vector<std::string> notes;

  template <class V>
  void fields(V& v) {
    v("orderings", orderings, "chains of estimator names expected best-first in position RMSE");
    v("ordering_condition", ordering_condition, "condition whose position RMSE the orderings compare");
    v("notes", notes, "lines report.md prints after the orderings: what the author knows of the results");
  }
};

/// The name an estimator node of `estimators:` goes by: its `name`, else its `type` ("" when it
/// has neither). ExperimentConfig::load gives a saved estimator `{file: ...}` the name its file has.
std::string estimator_name(const YAML::Node& node);
/// The estimator config `node` stands for: `node` itself, or for a saved estimator
/// `{file: PATH, name: N}` (PATH absolute, as ExperimentConfig::load leaves it) the config saved
/// there, renamed to N; a null node when that file cannot be read (building it will say why).
YAML::Node saved_estimator_view(const YAML::Node& node);

/// A whole experiment.
struct ExperimentConfig {
  std::string name = "experiment";
  std::uint64_t seed = 1;       ///< every split draw comes from it
  int threads = 0;              ///< test workers (0: every core)
  /// Fits run at once, each on an equal share of `threads` (0: up to `threads`; 1: one after
  /// another), estimator by estimator across the protocols. Tests always run one protocol after
  /// another, on every thread.
  int parallel_fits = 0;
  std::string cache_dir = "out/cache";  ///< simulated datasets, by content hash (relative to the working dir)
  std::map<std::string, DatasetSpec> datasets;
  std::vector<ProtocolSpec> protocols;
  /// Conditions to report (docs/benchmark.md): all, near, far, rows (one per grid y), beams>=3,
  /// in_view, out_of_view, wake, no_wake, y<=1.9, and conjunctions with '&'.
  std::vector<std::string> conditions = {"all", "near", "far", "rows"};
  YAML::Node estimators = YAML::Node(YAML::NodeType::Sequence);  ///< [{type: T, name: N, ...options}]
  EvalOptions eval;
  ReportOptions report;

  /// The file the config was read from and the overrides applied (for paths and messages).
  std::string source;
  std::vector<std::string> overrides;

  /// Loads `path` and applies `overrides`; ConfigError lists every problem with file:line or --set.
  static ExperimentConfig load(const std::string& path, const std::vector<std::string>& overrides = {});
  /// Resolves a path of the config relative to the experiment file's directory.
  std::string resolve_path(const std::string& p) const;
  /// The key of the dataset `protocol` fits on: its `dataset`, or the only one when it names none.
  std::string fitted_dataset(const ProtocolSpec& protocol) const;
  /// True for a cross-dataset protocol that fits and tests on one dataset (its held-out
  /// locations tested, the others fitted on).
  bool fits_on_its_test_dataset(const ProtocolSpec& protocol) const;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("name", name, "experiment name (metrics.json, report)");
    v("seed", seed, "seed of every random split");
    v("threads", threads, "test worker threads (0 = all cores)");
    v("parallel_fits", parallel_fits,
      "fits run at once, each on its share of the threads (0 = up to threads, 1 = one after another)");
    v("cache_dir", cache_dir, "where simulated datasets are cached by content hash");
    v("datasets", datasets, "name -> {simulate: sim config, set: [overrides]} or {dir: dataset}");
    v("protocols", protocols, "how each dataset is split into training and test");
    v("conditions", conditions, "slices of the test set to report");
    v("estimators", estimators, "estimators to build through the registry: [{type, name, ...options}]");
    v("eval", eval, "what eval computes from the truth");
    v("report", report, "seed spreads and expected orderings in report.md");
  }
};

/// The index in `cfg.estimators` of the estimator named `name` (its `name`, else its `type`;
/// "": the first). Throws ConfigError naming the experiment file and listing the names.
std::size_t find_estimator(const ExperimentConfig& cfg, const std::string& name);

/// The protocol whose result name is `name` ("": the first). Throws ConfigError naming the
/// experiment file and listing the protocols.
const ProtocolSpec& find_protocol(const ExperimentConfig& cfg, const std::string& name);

/// A copy of `cfg` that runs estimator `estimator` (an index into `cfg.estimators`) under
/// `protocol` only: `trifuse estimate` and `trifuse train` look at one fit of an experiment.
ExperimentConfig narrowed(const ExperimentConfig& cfg, std::size_t estimator, const ProtocolSpec& protocol);

}  // namespace trifuse::eval
