// LearnedEstimator (type `learned_net`): the paper's tri-modal network, or any of its ablation
// variants, behind the Estimator interface. It loads a checkpoint, or trains one in fit() on the
// training split (the trainer of train_options.hpp); it preprocesses each Observation with the
// same code training used (SamplePreprocessor), runs the network in eval mode under an inference
// guard, and returns the position, direction probabilities from d and a covariance calibrated on
// held-out residuals (ResidualCalibration), so that coverage95 is meaningful.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "trifuse/core/estimator.hpp"
#include "trifuse/core/estimator_registry.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/learned/network_config.hpp"
#include "trifuse/learned/residual_calibration.hpp"
#include "trifuse/learned/train_options.hpp"
#include "trifuse/learned/train_progress.hpp"

namespace trifuse::learned {

/// The broken-sensor checks run before the network (trifuse/core/sensor_health.hpp): a network
/// has no way to say its input is garbage, so a black or frozen camera or a saturated or stuck
/// pressure port makes the estimate invalid, naming the sensor. A dead ranger is not a fault here:
/// the heatmap is built from the beams that see the target (J < 4 is handled).
struct SensorCheckOptions {
  double black_level = 2.0;          ///< every channel's mean below this (8-bit): black (0: off)
  bool frozen_camera = true;         ///< an image byte-identical to the previous frame: frozen
  double max_plausible_pa = 5000.0;  ///< a port beyond this: saturated
  int stuck_run_samples = 10;        ///< identical trailing samples: stuck (0: off)

  template <class V>
  void fields(V& v) {
    v("black_level", black_level, "an image whose every channel mean is below this is black (0: off)");
    v("frozen_camera", frozen_camera, "an image identical to the previous frame is frozen");
    v("max_plausible_pa", max_plausible_pa, "a pressure port beyond this is saturated [Pa]");
    v("stuck_run_samples", stuck_run_samples, "identical trailing samples that mark a port as stuck (0: off)");
  }
};

struct LearnedEstimatorOptions {
  /// The architecture (configs/models/*.yaml), relative to the config file that names it; ""
  /// is NETWORK.md's configuration (configs/models/trimodal.yaml's values).
  std::string model;
  std::vector<std::string> model_set;  ///< overrides of the model config, "dotted.key=value"
  /// A trained checkpoint to load (relative to the config file); fit() then does not train.
  std::string checkpoint;
  /// Where fit() writes checkpoint.pt after every epoch (`trifuse train --out`); "" for none.
  std::string checkpoint_dir;
  bool resume = false;  ///< continue from checkpoint_dir's checkpoint when there is one
  /// Trained checkpoints by content key (training data, preprocessing, architecture, recipe),
  /// relative to the working directory: a later fit on the same data loads instead of training,
  /// and an interrupted one resumes. "" turns the cache off.
  std::string fit_cache_dir;
  TrainOptions train;
  /// Upper edges of the predicted-y bands of the residual covariance [m].
  std::vector<double> covariance_band_upper_y_m = {1.3, 2.4};
  double covariance_floor_m = 0.005;  ///< added in quadrature to every band's sigma
  int preprocess_workers = 0;         ///< threads preprocessing the training set (0: every core)
  /// LibTorch intra-op threads of one estimate() on the calling thread. 0: the thread's budget,
  /// which is every core in vehicle software and `eval.latency_threads` in a bench test worker.
  int inference_threads = 0;
  SensorCheckOptions sensor_checks;
  /// The OAFM and the range features read each ranger's consensus of its fresh pings
  /// (trifuse/core/range_consensus.hpp) instead of its latest ping, in training and inference.
  bool range_consensus = false;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("model", model, "architecture config (configs/models/*.yaml), relative to this file (\"\": NETWORK.md's)");
    v("model_set", model_set, "overrides of the model config: [\"dotted.key=value\", ...]");
    v("checkpoint", checkpoint, "trained checkpoint to load instead of training (relative to this file)");
    v("checkpoint_dir", checkpoint_dir, "fit() writes checkpoint.pt here after every epoch (\"\": none)");
    v("resume", resume, "continue from checkpoint_dir/checkpoint.pt when present");
    v("fit_cache_dir", fit_cache_dir, "reuse trained checkpoints by content key (\"\": off)");
    v("train", train);
    v("covariance_band_upper_y_m", covariance_band_upper_y_m, "upper edges of the covariance's y bands [m]");
    v("covariance_floor_m", covariance_floor_m, "added in quadrature to every band's sigma [m]");
    v("preprocess_workers", preprocess_workers, "threads preprocessing the training set (0: every core)");
    v("inference_threads", inference_threads, "LibTorch threads of one estimate (0: the thread's budget)");
    v("sensor_checks", sensor_checks);
    v("range_consensus", range_consensus,
      "the heatmap and range features read what most of each ranger's fresh pings agree on, not its latest ping");
  }
};

class LearnedEstimator : public Estimator {
 public:
  /// `source`: the config file the options came from (relative paths resolve against it).
  /// Throws ConfigError for invalid options or model config, ModelError for a checkpoint that
  /// cannot be read or whose architecture is not the model config's (naming both).
  LearnedEstimator(std::string name, LearnedEstimatorOptions options, const SensorRig& rig, const std::string& source);
  ~LearnedEstimator() override;
  LearnedEstimator(const LearnedEstimator&);

  std::string name() const override { return name_; }
  Modalities required() const override;
  PressureWindowShape pressure_window() const override;
  /// Trains the network on `train` (unless a checkpoint was given or the fit cache has one),
  /// then calibrates the covariance on the validation part.
  void fit(const LabelledSource& train) override;
  std::unique_ptr<Estimator> clone() const override;
  /// The options with the resolved architecture written to `dir`/<name>.model.yaml and, once
  /// trained, the weights and their calibration to `dir`/<name>.pt (as `checkpoint`).
  YAML::Node fitted_config(const std::string& dir) const override;
  /// Forgets the previous frame (the frozen-camera check).
  void reset() override;

  const NetworkConfig& network_config() const;
  /// Present once trained or loaded.
  bool trained() const;
  const ResidualCalibration& calibration() const;
  /// Per-epoch history of the training that produced the weights (a JSON array).
  std::string history_json() const;
  /// Progress hooks for the training fit() runs (a CLI progress bar).
  void set_progress(TrainProgress progress);

 protected:
  Estimate estimate_impl(const Observation& obs) override;

 private:
  struct Impl;
  std::string name_;
  std::shared_ptr<Impl> impl_;  ///< the trained model is shared (read-only) by clones
  TrainProgress progress_;
  cv::Mat previous_image_;      ///< the last frame seen, for the frozen-camera check

  /// Why a sensor the network reads is broken, or "".
  std::string sensor_fault(const Observation& obs);
};

/// A checkpoint's metadata as JSON: format, epochs done, finished, best epoch, the architecture
/// and recipe (YAML text), the calibration and the per-epoch history. Throws ModelError naming
/// the file when it is not a readable checkpoint.
std::string checkpoint_summary_json(const std::string& path);

/// Registers `learned_net`.
void register_learned_estimator(EstimatorRegistry& registry);

}  // namespace trifuse::learned
