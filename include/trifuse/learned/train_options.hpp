// TrainOptions: the recipe that trains the tri-modal network (the paper's section "Training"):
// loss weights, optimizer and learning-rate schedule, batch size, epochs, the validation part, and
// the augmentation that keeps the geometry. Every key is config (the `train:` section of a
// learned estimator); the defaults are the CPU recipe of configs/experiments/learned.yaml.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "trifuse/core/config.hpp"
#include "trifuse/core/problem.hpp"

namespace trifuse::learned {

enum class OptimizerKind {
  kSgd,    ///< SGD with momentum and weight decay (the paper)
  kAdamW,  ///< AdamW (decoupled weight decay)
};

enum class LrSchedule {
  kStep,      ///< lr divided by lr_step_gamma every lr_step_epochs (the paper: 0.1, /10 every 30)
  kOneCycle,  ///< linear warm-up to lr over one_cycle_warmup of the steps, then cosine to lr / 1e4
};

/// Which training samples are held out for validation, early stopping and the covariance.
enum class ValidationSplit {
  kFrames,     ///< every k-th frame of each case (what the paper protocol's test looks like)
  kLocations,  ///< whole locations (what unseen_locations' test looks like)
  kNone,       ///< no validation: the covariance comes from the training residuals
};

/// Augmentation that keeps the geometry: the camera is fixed, so nothing moves the target in the
/// image; ranges are jittered behind the heatmap, which is rebuilt. 0 turns each one off.
struct AugmentOptions {
  double brightness = 0.0;        ///< image gain drawn from 1 +- brightness
  double contrast = 0.0;          ///< contrast about the image mean drawn from 1 +- contrast
  double image_noise_sd = 0.0;    ///< additive Gaussian pixel noise, in units of full scale
  double blur_probability = 0.0;  ///< chance of a 3x3 box blur
  double turbidity = 0.0;         ///< blend toward the image mean by up to this fraction
  double range_jitter_m = 0.0;    ///< Gaussian jitter of each range before the heatmap [m]
  /// Chance that a ranger's reading is replaced by a spurious echo, uniform over the OAFM's
  /// [lower_m, upper_m], before the heatmap: the rangers' isolated outlier pings, which a network
  /// trained on few of them follows (docs/estimators.md).
  double range_outlier_probability = 0.0;
  double range_dropout_probability = 0.0;  ///< chance that a ranger's reading is dropped (no echo)
  double pressure_noise_pa = 0.0; ///< additive Gaussian noise on every pressure value [Pa]

  /// True when the ranges behind the heatmap are perturbed (and the heatmap rebuilt).
  bool ranges() const { return range_jitter_m > 0 || range_outlier_probability > 0 || range_dropout_probability > 0; }
  bool any() const {
    return brightness > 0 || contrast > 0 || image_noise_sd > 0 || blur_probability > 0 || turbidity > 0 ||
           ranges() || pressure_noise_pa > 0;
  }
  template <class V>
  void fields(V& v) {
    v("brightness", brightness, "image gain drawn uniformly from 1 +- brightness");
    v("contrast", contrast, "contrast about the image mean drawn uniformly from 1 +- contrast");
    v("image_noise_sd", image_noise_sd, "Gaussian pixel noise SD (fraction of full scale)");
    v("blur_probability", blur_probability, "probability of a 3x3 box blur");
    v("turbidity", turbidity, "blend toward the image mean by a uniform fraction up to this");
    v("range_jitter_m", range_jitter_m, "Gaussian jitter of the ranges behind the heatmap [m]");
    v("range_outlier_probability", range_outlier_probability,
      "chance a ranger's reading becomes a spurious echo, uniform over the OAFM's [lower_m, upper_m]");
    v("range_dropout_probability", range_dropout_probability, "chance a ranger's reading is dropped (no echo)");
    v("pressure_noise_pa", pressure_noise_pa, "Gaussian noise added to the pressure window [Pa]");
  }
};

struct TrainOptions {
  int epochs = 15;
  int batch_size = 64;
  OptimizerKind optimizer = OptimizerKind::kSgd;
  double learning_rate = 0.1;
  double momentum = 0.9;            ///< SGD momentum
  double weight_decay = 1e-4;
  LrSchedule schedule = LrSchedule::kStep;
  int lr_step_epochs = 30;
  double lr_step_gamma = 0.1;
  double one_cycle_warmup = 0.3;    ///< share of the steps spent warming up (one_cycle)
  std::vector<double> lambda = {1.0, 1.0, 1.0};  ///< smooth-L1 weights of p_xn, p_yn, d
  double smooth_l1_beta = 1.0;      ///< where smooth L1 turns from quadratic to linear
  ValidationSplit validation = ValidationSplit::kFrames;
  int validation_every = 10;        ///< frames: every k-th frame of a case is held out
  double validation_fraction = 0.15;///< locations: share of locations held out
  int early_stopping_patience = 0;  ///< epochs without a better validation loss before stopping (0: off)
  std::uint64_t seed = 1;           ///< initial weights, batch order, dropout, augmentation
  int threads = 0;                  ///< LibTorch threads while training (0: every core)
  int loader_workers = 1;           ///< threads assembling batches ahead
  AugmentOptions augment;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("epochs", epochs, "passes over the training part");
    v("batch_size", batch_size, "samples per mini-batch");
    v("optimizer", optimizer, "sgd | adamw");
    v("learning_rate", learning_rate, "initial (step) or peak (one_cycle) learning rate");
    v("momentum", momentum, "SGD momentum");
    v("weight_decay", weight_decay, "L2 weight decay (SGD) or decoupled weight decay (AdamW)");
    v("schedule", schedule, "step | one_cycle");
    v("lr_step_epochs", lr_step_epochs, "step: epochs between learning-rate drops");
    v("lr_step_gamma", lr_step_gamma, "step: factor of each drop");
    v("one_cycle_warmup", one_cycle_warmup, "one_cycle: share of the steps spent warming up");
    v("lambda", lambda, "smooth-L1 loss weights of p_xn, p_yn and d");
    v("smooth_l1_beta", smooth_l1_beta, "smooth-L1 threshold between the quadratic and linear parts");
    v("validation", validation, "frames | locations | none: what is held out of the training split");
    v("validation_every", validation_every, "frames: every k-th frame of a case is held out");
    v("validation_fraction", validation_fraction, "locations: share of the locations held out");
    v("early_stopping_patience", early_stopping_patience, "epochs without improvement before stopping (0: off)");
    v("seed", seed, "seed of the initial weights, batch order, dropout and augmentation");
    v("threads", threads, "LibTorch threads while training (0: every core)");
    v("loader_workers", loader_workers, "threads assembling batches ahead of the network");
    v("augment", augment);
  }
};

}  // namespace trifuse::learned

namespace trifuse::config {
template <>
struct EnumNames<learned::OptimizerKind> {
  static std::vector<std::pair<learned::OptimizerKind, const char*>> items() {
    return {{learned::OptimizerKind::kSgd, "sgd"}, {learned::OptimizerKind::kAdamW, "adamw"}};
  }
};
template <>
struct EnumNames<learned::LrSchedule> {
  static std::vector<std::pair<learned::LrSchedule, const char*>> items() {
    return {{learned::LrSchedule::kStep, "step"}, {learned::LrSchedule::kOneCycle, "one_cycle"}};
  }
};
template <>
struct EnumNames<learned::ValidationSplit> {
  static std::vector<std::pair<learned::ValidationSplit, const char*>> items() {
    return {{learned::ValidationSplit::kFrames, "frames"},
            {learned::ValidationSplit::kLocations, "locations"},
            {learned::ValidationSplit::kNone, "none"}};
  }
};
}  // namespace trifuse::config
