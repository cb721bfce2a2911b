#include "trifuse/learned/train_options.hpp"

#include <cmath>

namespace trifuse::learned {

namespace {

void validate_augment(const AugmentOptions& a, Problems& p) {
  const auto in01 = [&](double v, const char* key) {
    p.require(std::isfinite(v) && v >= 0 && v <= 1, std::string("augment.") + key, "must be in [0, 1]");
  };
  in01(a.brightness, "brightness");
  in01(a.contrast, "contrast");
  in01(a.image_noise_sd, "image_noise_sd");
  in01(a.blur_probability, "blur_probability");
  in01(a.turbidity, "turbidity");
  p.require(std::isfinite(a.range_jitter_m) && a.range_jitter_m >= 0, "augment.range_jitter_m", "must be >= 0");
  in01(a.range_outlier_probability, "range_outlier_probability");
  in01(a.range_dropout_probability, "range_dropout_probability");
  p.require(std::isfinite(a.pressure_noise_pa) && a.pressure_noise_pa >= 0, "augment.pressure_noise_pa", "must be >= 0");
}

}  // namespace

std::vector<Problem> TrainOptions::validate() const {
  Problems p;
  p.require(epochs >= 1, "epochs", "must be >= 1");
  p.require(batch_size >= 1, "batch_size", "must be >= 1");
  p.require(std::isfinite(learning_rate) && learning_rate > 0, "learning_rate", "must be > 0");
  p.require(std::isfinite(momentum) && momentum >= 0 && momentum < 1, "momentum", "must be in [0, 1)");
  p.require(std::isfinite(weight_decay) && weight_decay >= 0, "weight_decay", "must be >= 0");
  p.require(lr_step_epochs >= 1, "lr_step_epochs", "must be >= 1");
  p.require(std::isfinite(lr_step_gamma) && lr_step_gamma > 0 && lr_step_gamma <= 1, "lr_step_gamma", "must be in (0, 1]");
  p.require(std::isfinite(one_cycle_warmup) && one_cycle_warmup >= 0 && one_cycle_warmup < 1, "one_cycle_warmup",
            "must be in [0, 1)");
  p.require(lambda.size() == 3, "lambda", "must list 3 weights (p_xn, p_yn, d), got " + std::to_string(lambda.size()));
  for (double l : lambda) p.require(std::isfinite(l) && l >= 0, "lambda", "weights must be >= 0");
  p.require(std::isfinite(smooth_l1_beta) && smooth_l1_beta > 0, "smooth_l1_beta", "must be > 0");
  p.require(validation_every >= 2, "validation_every", "must be >= 2");
  p.require(std::isfinite(validation_fraction) && validation_fraction > 0 && validation_fraction < 1,
            "validation_fraction", "must be in (0, 1)");
  p.require(early_stopping_patience >= 0, "early_stopping_patience", "must be >= 0");
  p.require(early_stopping_patience == 0 || validation != ValidationSplit::kNone, "early_stopping_patience",
            "early stopping needs a validation part (validation: frames or locations)");
  p.require(threads >= 0, "threads", "must be >= 0");
  p.require(loader_workers >= 0, "loader_workers", "must be >= 0");
  validate_augment(augment, p);
  return p.take();
}

}  // namespace trifuse::learned
