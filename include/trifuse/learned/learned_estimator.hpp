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

#include "trifuse/core/estimator.hpp"
#include "trifuse/core/estimator_registry.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/learned/network_config.hpp"
#include "trifuse/learned/residual_calibration.hpp"
#include "trifuse/learned/train_options.hpp"
#include "trifuse/learned/train_progress.hpp"

namespace trifuse::learned {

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
};

/// Registers `learned_net`.
void register_learned_estimator(EstimatorRegistry& registry);

}  // namespace trifuse::learned
