#include "trifuse/learned/learned_estimator.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include "learned/checkpoint.hpp"
#include "learned/trainer.hpp"
#include "trifuse/core/atomic_file.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/core/sensor_health.hpp"
#include "trifuse/core/thread_budget.hpp"
#include "trifuse/learned/range_sampler.hpp"
#include "trifuse/learned/sample_cache.hpp"
#include "trifuse/learned/sample_preprocessor.hpp"

namespace trifuse::learned {

namespace fs = std::filesystem;

namespace {

std::string resolve(const std::string& p, const std::string& source) {
  if (p.empty() || fs::path(p).is_absolute() || source.empty()) return p;
  return (fs::path(source).parent_path() / p).lexically_normal().string();
}

std::string hex_key(const std::string& text) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(case_key(text)));
  return hex;
}

// What this estimator's log lines start with: the harness's label of the fit under way (which
// names protocol and estimator), else the estimator's name.
std::string log_prefix(const std::string& name) {
  return thread_work_label().empty() ? name + ": " : thread_work_label();
}

// Splits the cache into training and validation indices (TrainOptions::validation).
void split_validation(const SampleCache& cache, const TrainOptions& o, std::vector<std::size_t>& train,
                      std::vector<std::size_t>& val) {
  train.clear();
  val.clear();
  if (o.validation == ValidationSplit::kNone) {
    for (std::size_t i = 0; i < cache.size(); ++i) train.push_back(i);
    return;
  }
  if (o.validation == ValidationSplit::kFrames) {
    std::vector<std::size_t> rank(cache.case_ids().size(), 0);
    for (std::size_t i = 0; i < cache.size(); ++i)
      (++rank[cache.case_of(i)] % static_cast<std::size_t>(o.validation_every) == 0 ? val : train).push_back(i);
    return;
  }
  // Locations: a location is a true position to the centimetre (all actions at one place).
  const auto location = [&](std::size_t i) {
    return std::make_pair(std::lround(cache.target(i)[0] * 200.0), std::lround(cache.target(i)[1] * 400.0));
  };
  std::set<std::pair<long, long>> places;
  for (std::size_t i = 0; i < cache.size(); ++i) places.insert(location(i));
  std::vector<std::pair<long, long>> order(places.begin(), places.end());
  std::shuffle(order.begin(), order.end(), std::mt19937_64(o.seed));
  const auto held = static_cast<std::size_t>(std::max(1.0, std::round(o.validation_fraction * order.size())));
  const std::set<std::pair<long, long>> out(order.begin(), order.begin() + std::min(held, order.size()));
  for (std::size_t i = 0; i < cache.size(); ++i) (out.count(location(i)) ? val : train).push_back(i);
}

// The options that change the trained network or its calibration (not where files go, nor how
// many threads compute it): part of the fit cache's key. The thread count does change the last
// bits of the weights (LibTorch's reductions split by thread), but not the recipe: a network
// cached by a training on another count is reused (docs/benchmark.md, "Fits side by side").
std::string result_options_yaml(const LearnedEstimatorOptions& o) {
  YAML::Node n = config::to_yaml(o);
  for (const char* k : {"checkpoint", "checkpoint_dir", "resume", "fit_cache_dir", "preprocess_workers", "inference_threads",
                        "model"}) n.remove(k);
  n["train"].remove("threads");
  n["train"].remove("loader_workers");
  // Keys added after networks were cached enter the key only when set, so that the networks
  // trained before them keep theirs.
  for (const char* k : {"range_outlier_probability", "range_dropout_probability"})
    if (n["train"]["augment"][k].as<double>() == 0.0) n["train"]["augment"].remove(k);
  if (!o.range_consensus) n.remove("range_consensus");
  return config::dump(n);
}

// LibTorch's intra-op thread count for the calling thread (OpenMP keeps it per thread). Set only
// when it differs: a change also resizes LibTorch's shared worker pool.
void use_inference_threads(int threads) {
  if (torch::get_num_threads() != threads) torch::set_num_threads(threads);
}

}  // namespace

std::vector<Problem> LearnedEstimatorOptions::validate() const {
  Problems p;
  p.nested("train", train.validate());
  for (double y : covariance_band_upper_y_m) p.require(std::isfinite(y) && y > 0, "covariance_band_upper_y_m", "edges must be > 0");
  p.require(std::isfinite(covariance_floor_m) && covariance_floor_m > 0, "covariance_floor_m", "must be > 0");
  p.require(preprocess_workers >= 0, "preprocess_workers", "must be >= 0");
  p.require(inference_threads >= 0, "inference_threads", "must be >= 0");
  p.require(!resume || !checkpoint_dir.empty(), "resume", "needs checkpoint_dir");
  p.require(std::isfinite(sensor_checks.black_level) && sensor_checks.black_level >= 0, "sensor_checks.black_level",
            "must be >= 0");
  p.require(sensor_checks.max_plausible_pa > 0, "sensor_checks.max_plausible_pa", "must be > 0");
  p.require(sensor_checks.stuck_run_samples == 0 || sensor_checks.stuck_run_samples >= 2,
            "sensor_checks.stuck_run_samples", "must be 0 (off) or >= 2");
  return p.take();
}

struct LearnedEstimator::Impl {
  LearnedEstimatorOptions options;
  std::string model_source;  ///< the model config file, for messages
  NetworkConfig cfg;
  SensorRig rig;
  std::shared_ptr<const SamplePreprocessor> pre;
  TrimodalNet net{nullptr};
  ResidualCalibration calibration;
  std::string history_json = "[]";
  CheckpointMeta meta;  ///< of the weights in `net` (what fitted_config() saves with them)

  void load(const std::string& path) {
    CheckpointFile file(path);
    load(file);
  }
  void load(CheckpointFile& file) {
    const CheckpointMeta& meta = file.meta();
    const std::string& path = file.path();
    check_architecture(meta, path, cfg, model_source);
    if (!meta.finished || meta.calibration_yaml.empty())
      throw ModelError(path + ": the checkpoint's training did not finish (epoch " + std::to_string(meta.epochs_done) +
                       "); resume it with `trifuse train ... --resume`");
    TrimodalNet n = make_trimodal_net(cfg, 0);
    file.load_weights(n, nullptr, nullptr);
    n->eval();
    calibration = ResidualCalibration::from_yaml(meta.calibration_yaml, path);
    history_json = meta.history_json;
    this->meta = meta;
    net = n;
  }
};

LearnedEstimator::LearnedEstimator(std::string name, LearnedEstimatorOptions options, const SensorRig& rig,
                                   const std::string& source)
    : name_(std::move(name)), impl_(std::make_shared<Impl>()) {
  Impl& m = *impl_;
  if (options.model.empty()) {
    m.model_source = "the built-in model (NETWORK.md)";
    config::load_with_overrides(m.cfg, YAML::Node(YAML::NodeType::Map), source + ": " + name_ + ".model_set",
                                options.model_set);
  } else {
    m.model_source = resolve(options.model, source);
    m.cfg = NetworkConfig::load(m.model_source, options.model_set);
  }
  m.rig = rig;
  m.pre = std::make_shared<const SamplePreprocessor>(m.cfg, rig, options.range_consensus);
  if (!options.checkpoint.empty()) {
    options.checkpoint = resolve(options.checkpoint, source);
    m.load(options.checkpoint);
  }
  m.options = std::move(options);
}

LearnedEstimator::~LearnedEstimator() = default;
LearnedEstimator::LearnedEstimator(const LearnedEstimator&) = default;

Modalities LearnedEstimator::required() const {
  const NetworkConfig& c = impl_->cfg;
  Modalities m;
  if (c.uses_image()) m |= Modality::kCamera;
  if (c.uses_acoustic()) m |= Modality::kAcoustic;
  if (c.uses_pressure()) m |= Modality::kPressure;
  return m;
}

PressureWindowShape LearnedEstimator::pressure_window() const { return impl_->pre->pressure_window().request(); }
const NetworkConfig& LearnedEstimator::network_config() const { return impl_->cfg; }
bool LearnedEstimator::trained() const { return static_cast<bool>(impl_->net); }
const ResidualCalibration& LearnedEstimator::calibration() const { return impl_->calibration; }
std::string LearnedEstimator::history_json() const { return impl_->history_json; }
void LearnedEstimator::set_progress(TrainProgress progress) { progress_ = std::move(progress); }
std::unique_ptr<Estimator> LearnedEstimator::clone() const { return std::make_unique<LearnedEstimator>(*this); }

void LearnedEstimator::fit(const LabelledSource& source) {
  if (!impl_->options.checkpoint.empty()) return;  // a given checkpoint is used as it is
  auto m = std::make_shared<Impl>(*impl_);        // clones keep the model they shared
  const LearnedEstimatorOptions& o = m->options;
  const std::string content = source.content_key();
  const std::string data_key = content.empty() ? "" : hex_key(content + "\n" + m->pre->preprocessing_id());
  const std::string fit_key = data_key.empty() ? "" : hex_key(data_key + network_yaml(m->cfg) + result_options_yaml(o));
  std::string ckpt;
  bool resume = o.resume;
  if (!o.checkpoint_dir.empty()) {
    ckpt = (fs::path(o.checkpoint_dir) / "checkpoint.pt").string();
  } else if (!o.fit_cache_dir.empty() && !fit_key.empty()) {
    ckpt = (fs::path(o.fit_cache_dir) / ("fit-" + fit_key + ".pt")).string();
    resume = true;
  }
  if (resume && !ckpt.empty() && fs::exists(ckpt)) {
    CheckpointFile file(ckpt);
    if (file.meta().finished) {
      spdlog::info("{}using the trained checkpoint {}", log_prefix(name_), ckpt);
      m->load(file);
      impl_ = m;
      return;
    }
  }
  const int workers = threads_or_budget(o.preprocess_workers);
  const SampleCache cache = o.fit_cache_dir.empty() || data_key.empty()
                                ? SampleCache::build(source, *m->pre, workers)
                                : SampleCache::open_or_build(o.fit_cache_dir, content, source, *m->pre, workers);
  std::vector<std::size_t> train, val;
  split_validation(cache, o.train, train, val);
  spdlog::info("{}training on {} samples, validating on {} ({} epochs)", log_prefix(name_), train.size(), val.size(),
               o.train.epochs);
  Trainer trainer(m->cfg, o.train, *m->pre);
  CheckpointMeta meta;
  TrimodalNet net = trainer.run(cache, train, val, ckpt, resume, data_key, progress_, meta);
  const std::vector<std::size_t>& held = val.empty() ? train : val;
  const auto pred = predict_samples(net, cache, held, static_cast<std::size_t>(o.train.batch_size));
  std::vector<Residual> residuals;
  for (std::size_t k = 0; k < held.size(); ++k) {
    const float* t = cache.target(held[k]);
    residuals.push_back({{2.0 * pred[k][0], 4.0 * pred[k][1]}, {2.0 * t[0], 4.0 * t[1]}, pred[k][2], t[2]});
  }
  m->calibration = ResidualCalibration::fit(residuals, o.covariance_band_upper_y_m, 20, o.covariance_floor_m);
  meta.calibration_yaml = m->calibration.to_yaml();
  meta.finished = true;
  if (!ckpt.empty()) save_checkpoint(ckpt, meta, net, nullptr, nullptr);
  m->history_json = meta.history_json;
  m->meta = meta;
  m->net = net;
  impl_ = m;
}

YAML::Node LearnedEstimator::fitted_config(const std::string& dir) const {
  const Impl& m = *impl_;
  std::string base = name_;
  for (char& c : base)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  // Another network saved into `dir` (a pipeline's members of one name) keeps its files.
  std::string stem = base;
  for (int k = 2; fs::exists(fs::path(dir) / (stem + ".model.yaml")); ++k) stem = base + "_" + std::to_string(k);
  LearnedEstimatorOptions o = m.options;
  // The architecture as resolved (model file and overrides), beside the config.
  const std::string model_file = stem + ".model.yaml";
  write_file_atomically((fs::path(dir) / model_file).string(), network_yaml(m.cfg));
  o.model = model_file;
  o.model_set.clear();
  o.checkpoint_dir.clear();
  o.resume = false;
  o.checkpoint.clear();
  if (m.net) {
    o.checkpoint = stem + ".pt";
    TrimodalNet net = m.net;
    save_checkpoint((fs::path(dir) / o.checkpoint).string(), m.meta, net, nullptr, nullptr);
  }
  return estimator_config("learned_net", name_, config::to_yaml(o));
}

void LearnedEstimator::reset() { previous_image_.release(); }

std::string LearnedEstimator::sensor_fault(const Observation& obs) {
  const SensorCheckOptions& c = impl_->options.sensor_checks;
  const NetworkConfig& cfg = impl_->cfg;
  if (cfg.uses_pressure() && obs.pressure) {
    std::string why = pressure_port_fault(obs.pressure->p_rel_pa, c.max_plausible_pa, c.stuck_run_samples);
    if (!why.empty()) return why;
  }
  if (cfg.uses_image() && obs.stereo) {
    const cv::Mat& image = cfg.oafm.eye == Eye::kLeft ? obs.stereo->left : obs.stereo->right;
    if (c.black_level > 0) {
      std::string why = black_image_fault(image, c.black_level);
      if (!why.empty()) return why;
    }
    if (c.frozen_camera) {
      std::string why = frozen_image_fault(image, previous_image_);
      previous_image_ = image.clone();  // a clone: clones of this estimator never share the buffer
      if (!why.empty()) return why;
    }
  }
  return {};
}

Estimate LearnedEstimator::estimate_impl(const Observation& obs) {
  Impl& m = *impl_;  // the network is only read (eval mode, inference guard)
  if (std::string why = sensor_fault(obs); !why.empty()) return Estimate::invalid(why, InvalidReason::kBadInput);
  PreprocessedSample s;
  try {
    s = m.pre->preprocess(obs);
  } catch (const ModelError& e) {
    return Estimate::invalid(e.what(), InvalidReason::kBadInput);  // a missing or malformed part
  }
  if (!m.net) return Estimate::invalid("not trained: fit() it or give a checkpoint", InvalidReason::kNotReady);
  const SampleLayout& l = m.pre->layout();
  BatchBuffers b;
  b.size = 1;
  b.image.resize(image_floats(l));
  if (l.rgb_bytes) decode_image(l, s.rgb.data(), l.heatmap_bytes ? s.heatmap.data() : nullptr, b.image.data());
  b.pressure = s.pressure;
  b.ranges = s.ranges;
  use_inference_threads(threads_or_budget(m.options.inference_threads));
  torch::InferenceMode guard;
  const torch::Tensor y = m.net->forward(to_network_batch(b, m.cfg, l)).contiguous();
  const float* p = y.data_ptr<float>();
  Estimate e;
  e.position_world_m = {2.0 * p[0], 4.0 * p[1]};
  if (!e.position_world_m.allFinite())
    return Estimate::invalid("the network gave a non-finite output", InvalidReason::kInternalError);
  e.valid = true;
  e.covariance_m2 = m.calibration.covariance_at(e.position_world_m.y());
  e.d = std::clamp(static_cast<double>(p[2]), 0.0, 1.0);
  e.direction_prob = m.calibration.direction_prob(e.d);
  return e;
}

std::string checkpoint_summary_json(const std::string& path) {
  const CheckpointMeta m = read_checkpoint_meta(path);
  nlohmann::json j = {{"checkpoint", path},          {"format", kCheckpointFormat},  {"epochs_done", m.epochs_done},
                      {"finished", m.finished},      {"best_epoch", m.best_epoch},   {"data_key", m.data_key},
                      {"network_yaml", m.network_yaml}, {"train_yaml", m.train_yaml},
                      {"calibration_yaml", m.calibration_yaml},
                      {"history", nlohmann::json::parse(m.history_json.empty() ? "[]" : m.history_json)}};
  return j.dump(2);
}

void register_learned_estimator(EstimatorRegistry& registry) {
  registry.add("learned_net",
               "the paper's tri-modal network (or an ablation variant, by model config) in LibTorch: trained in fit() "
               "or loaded from a checkpoint; covariance from held-out residuals",
               [](const EstimatorSpec& spec) -> std::unique_ptr<Estimator> {
                 if (spec.rig == nullptr) throw ConfigError({spec.path + ": learned_net needs the sensor rig"});
                 auto o = config::load<LearnedEstimatorOptions>(spec.options, spec.source, spec.path);
                 return std::make_unique<LearnedEstimator>(spec.name, std::move(o), *spec.rig, spec.source);
               },
               [] { return config::to_yaml(LearnedEstimatorOptions{}); });
}

}  // namespace trifuse::learned
