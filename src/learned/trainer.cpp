#include "learned/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include "learned/augmentation.hpp"
#include "trifuse/core/splitmix.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/core/thread_budget.hpp"

namespace trifuse::learned {

namespace {

using Clock = std::chrono::steady_clock;

std::uint64_t epoch_seed(std::uint64_t seed, int epoch) { return splitmix64(splitmix64(seed) ^ splitmix64(static_cast<std::uint64_t>(epoch) + 7)); }

torch::Tensor weighted_loss(const torch::Tensor& pred, const torch::Tensor& target, const std::vector<double>& lambda,
                            double beta) {
  const torch::Tensor per = torch::smooth_l1_loss(pred, target, torch::Reduction::None, beta).mean(0);  // 3
  torch::Tensor loss = per[0] * lambda[0];
  for (int k = 1; k < 3; ++k) loss = loss + per[k] * lambda[static_cast<std::size_t>(k)];
  return loss;
}

std::unique_ptr<torch::optim::Optimizer> make_optimizer(TrimodalNet& net, const TrainOptions& o) {
  if (o.optimizer == OptimizerKind::kAdamW)
    return std::make_unique<torch::optim::AdamW>(net->parameters(),
                                                 torch::optim::AdamWOptions(o.learning_rate).weight_decay(o.weight_decay));
  return std::make_unique<torch::optim::SGD>(
      net->parameters(), torch::optim::SGDOptions(o.learning_rate).momentum(o.momentum).weight_decay(o.weight_decay));
}

void set_lr(torch::optim::Optimizer& opt, double lr) {
  for (auto& g : opt.param_groups()) g.options().set_lr(lr);
}

void copy_weights(TrimodalNet& from, TrimodalNet& to) {
  torch::NoGradGuard guard;
  auto a = from->named_parameters(), b = to->named_parameters();
  for (const auto& kv : a) b[kv.key()].copy_(kv.value());
  auto c = from->named_buffers(), d = to->named_buffers();
  for (const auto& kv : c) d[kv.key()].copy_(kv.value());
}

// Validation loss (no augmentation), RMSE in metres and direction accuracy.
EpochRecord evaluate(TrimodalNet& net, const SampleCache& cache, const std::vector<std::size_t>& val,
                     const TrainOptions& o) {
  EpochRecord r;
  r.val_loss = r.val_rmse_x_m = r.val_rmse_y_m = r.val_direction_accuracy = std::nan("");
  if (val.empty()) return r;
  const auto pred = predict_samples(net, cache, val, static_cast<std::size_t>(std::max(o.batch_size, 1)));
  std::vector<float> p, t;
  double ex = 0, ey = 0, hits = 0;
  const auto cls = [](double d) { return std::lround(std::clamp(d, 0.0, 1.0) * 2.0); };
  for (std::size_t k = 0; k < val.size(); ++k) {
    const float* target = cache.target(val[k]);
    p.insert(p.end(), pred[k].begin(), pred[k].end());
    t.insert(t.end(), target, target + 3);
    ex += std::pow(2.0 * (pred[k][0] - target[0]), 2);
    ey += std::pow(4.0 * (pred[k][1] - target[1]), 2);
    hits += cls(pred[k][2]) == cls(target[2]) ? 1 : 0;
  }
  const auto n_rows = static_cast<std::int64_t>(val.size());
  const double loss = weighted_loss(torch::from_blob(p.data(), {n_rows, 3}), torch::from_blob(t.data(), {n_rows, 3}),
                                    o.lambda, o.smooth_l1_beta).item<double>();
  const double n = static_cast<double>(val.size());
  r.val_loss = loss;
  r.val_rmse_x_m = std::sqrt(ex / n);
  r.val_rmse_y_m = std::sqrt(ey / n);
  r.val_direction_accuracy = hits / n;
  return r;
}

nlohmann::json to_json(const EpochRecord& r) {
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"epoch", r.epoch},           {"learning_rate", r.learning_rate}, {"train_loss", num(r.train_loss)},
          {"val_loss", num(r.val_loss)}, {"val_rmse_x_m", num(r.val_rmse_x_m)}, {"val_rmse_y_m", num(r.val_rmse_y_m)},
          {"val_direction_accuracy", num(r.val_direction_accuracy)}, {"samples_per_s", r.samples_per_s},
          {"seconds", r.seconds}};
}

// Sets LibTorch's intra-op threads for this thread's training (0: the thread's budget, every core
// unless the harness runs fits side by side) and restores the count it had before.
class TorchThreads {
 public:
  explicit TorchThreads(int n) : previous_(torch::get_num_threads()) { torch::set_num_threads(threads_or_budget(n)); }
  ~TorchThreads() { torch::set_num_threads(previous_); }

 private:
  int previous_;
};

}  // namespace

std::atomic<bool>& training_stop_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

NetworkBatch to_network_batch(BatchBuffers& b, const NetworkConfig& cfg, const SampleLayout& l) {
  NetworkBatch nb;
  const auto B = static_cast<std::int64_t>(b.size);
  const std::int64_t n = l.size_px;
  if (cfg.uses_image()) nb.image = torch::from_blob(b.image.data(), {B, cfg.image_channels(), n, n});
  if (cfg.uses_pressure())
    nb.pressure = torch::from_blob(b.pressure.data(), {B, cfg.input.pressure_ports, cfg.input.pressure_samples});
  if (cfg.uses_range_features()) nb.ranges = torch::from_blob(b.ranges.data(), {B, cfg.range_features()});
  return nb;
}

std::vector<std::array<float, 3>> predict_samples(TrimodalNet& net, const SampleCache& cache,
                                                  const std::vector<std::size_t>& indices, std::size_t batch_size) {
  net->eval();
  torch::InferenceMode guard;
  BatchLoader loader(cache, indices, batch_size, false, 0, 0);
  loader.start_epoch(0);
  std::vector<std::array<float, 3>> out;
  out.reserve(indices.size());
  BatchBuffers b;
  while (loader.next(b)) {
    const torch::Tensor y = net->forward(to_network_batch(b, net->config(), cache.layout())).contiguous();
    const float* p = y.data_ptr<float>();
    for (std::size_t s = 0; s < b.size; ++s) out.push_back({p[3 * s], p[3 * s + 1], p[3 * s + 2]});
  }
  return out;
}

std::string recipe_yaml(const TrainOptions& options) {
  YAML::Node n = config::to_yaml(options);
  for (const char* k : {"epochs", "threads", "loader_workers"}) n.remove(k);
  return config::dump(n);
}

Trainer::Trainer(NetworkConfig cfg, TrainOptions options, const SamplePreprocessor& pre)
    : cfg_(std::move(cfg)), opt_(std::move(options)), pre_(pre) {
  const auto problems = opt_.validate();
  if (!problems.empty()) {
    std::vector<std::string> lines;
    for (const auto& p : problems) lines.push_back("train." + p.to_string());
    throw ConfigError(lines);
  }
}

double Trainer::learning_rate(int epoch, std::size_t step, std::size_t steps_per_epoch) const {
  if (opt_.schedule == LrSchedule::kStep)
    return opt_.learning_rate * std::pow(opt_.lr_step_gamma, std::floor(epoch / std::max(opt_.lr_step_epochs, 1)));
  const double total = static_cast<double>(opt_.epochs) * static_cast<double>(std::max<std::size_t>(steps_per_epoch, 1));
  const double s = static_cast<double>(epoch) * static_cast<double>(steps_per_epoch) + static_cast<double>(step);
  const double warm = std::max(1.0, opt_.one_cycle_warmup * total);
  const double lr0 = opt_.learning_rate;
  if (s < warm) return lr0 / 25.0 + (lr0 - lr0 / 25.0) * s / warm;
  const double f = std::min(1.0, (s - warm) / std::max(1.0, total - warm));
  const double lr_end = lr0 / 1e4;
  return lr_end + 0.5 * (lr0 - lr_end) * (1.0 + std::cos(M_PI * f));
}

TrimodalNet Trainer::run(const SampleCache& cache, const std::vector<std::size_t>& train,
                         const std::vector<std::size_t>& val, const std::string& checkpoint_path, bool resume,
                         const std::string& data_key, const TrainProgress& progress, CheckpointMeta& meta) {
  if (train.size() < 2)
    throw ModelError("training: the training part has " + std::to_string(train.size()) +
                     " sample(s); BatchNorm needs at least 2 (a smaller validation share, or more data)");
  const TorchThreads threads(opt_.threads);
  TrimodalNet net = make_trimodal_net(cfg_, opt_.seed), best = make_trimodal_net(cfg_, opt_.seed);
  auto optimizer = make_optimizer(net, opt_);
  meta = CheckpointMeta{network_yaml(cfg_), recipe_yaml(opt_), data_key};
  nlohmann::json history = nlohmann::json::array();
  if (resume && !checkpoint_path.empty() && std::filesystem::exists(checkpoint_path)) {
    CheckpointFile file(checkpoint_path);
    const CheckpointMeta old = file.meta();
    check_architecture(old, checkpoint_path, cfg_, "the model config");
    if (old.train_yaml != meta.train_yaml)
      throw ModelError(checkpoint_path + ": the checkpoint was trained with another recipe; resume needs the same `train` "
                       "options (epochs and threads excepted)");
    if (old.data_key != data_key)
      throw ModelError(checkpoint_path + ": the checkpoint was trained on other data (" + old.data_key + ", now " + data_key + ")");
    file.load_weights(net, &best, optimizer.get());
    meta = old;
    meta.finished = false;
    history = nlohmann::json::parse(old.history_json.empty() ? "[]" : old.history_json);
    spdlog::info("{}training: resuming {} after epoch {}", thread_work_label(), checkpoint_path, old.epochs_done);
  }
  const bool stopping = opt_.early_stopping_patience > 0 && !val.empty();
  BatchLoader loader(cache, train, static_cast<std::size_t>(opt_.batch_size), true, opt_.seed, opt_.loader_workers);
  const std::size_t steps = loader.batches_per_epoch();
  for (int epoch = meta.epochs_done; epoch < opt_.epochs; ++epoch) {
    if (stopping && meta.best_epoch > 0 && epoch - meta.best_epoch >= opt_.early_stopping_patience) break;
    const auto t0 = Clock::now();
    net->seed_dropout(epoch_seed(opt_.seed, epoch));
    net->train();
    loader.start_epoch(static_cast<std::uint64_t>(epoch));
    if (progress.begin_epoch) progress.begin_epoch(epoch + 1, opt_.epochs, train.size());
    EpochRecord rec;
    rec.epoch = epoch + 1;
    rec.learning_rate = learning_rate(epoch, 0, steps);
    double loss_sum = 0;
    std::size_t step = 0, seen = 0;
    BatchBuffers b;
    while (loader.next(b)) {
      if (training_stop_flag().load())
        throw TrainingStopped("training stopped during epoch " + std::to_string(epoch + 1) +
                              (checkpoint_path.empty() ? "" : "; " + checkpoint_path + " holds every finished epoch"));
      augment_batch(b, cache, pre_, opt_.augment, epoch_seed(opt_.seed, epoch));
      set_lr(*optimizer, learning_rate(epoch, step, steps));
      const NetworkBatch nb = to_network_batch(b, cfg_, cache.layout());
      const torch::Tensor target = torch::from_blob(b.target.data(), {static_cast<std::int64_t>(b.size), 3});
      const torch::Tensor loss = weighted_loss(net->forward(nb), target, opt_.lambda, opt_.smooth_l1_beta);
      const double loss_value = loss.item<double>();
      if (!std::isfinite(loss_value))
        throw ModelError("training diverged: the loss is not finite in epoch " + std::to_string(epoch + 1) +
                         " (lower train.learning_rate)");
      optimizer->zero_grad();
      loss.backward();
      optimizer->step();
      loss_sum += loss_value;
      ++step;
      seen += b.size;
      const double sps = static_cast<double>(seen) / std::chrono::duration<double>(Clock::now() - t0).count();
      if (progress.tick) progress.tick(b.size, loss_sum / static_cast<double>(step), sps);
    }
    rec.train_loss = loss_sum / static_cast<double>(std::max<std::size_t>(step, 1));
    rec.samples_per_s = static_cast<double>(seen) / std::chrono::duration<double>(Clock::now() - t0).count();
    const EpochRecord v = evaluate(net, cache, val, opt_);
    rec.val_loss = v.val_loss;
    rec.val_rmse_x_m = v.val_rmse_x_m;
    rec.val_rmse_y_m = v.val_rmse_y_m;
    rec.val_direction_accuracy = v.val_direction_accuracy;
    rec.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (stopping && (meta.best_epoch == 0 || rec.val_loss < meta.best_val_loss)) {
      meta.best_epoch = rec.epoch;
      meta.best_val_loss = rec.val_loss;
      copy_weights(net, best);
    }
    meta.epochs_done = epoch + 1;
    history.push_back(to_json(rec));
    meta.history_json = history.dump();
    if (!checkpoint_path.empty()) save_checkpoint(checkpoint_path, meta, net, stopping ? &best : nullptr, optimizer.get());
    spdlog::info("{}epoch {}/{}: loss {:.5f}, val loss {:.5f}, val RMSE x {:.3f} m y {:.3f} m, direction {:.3f}, "
                 "{:.0f} samples/s, {:.1f} s",
                 thread_work_label(), rec.epoch, opt_.epochs, rec.train_loss, rec.val_loss, rec.val_rmse_x_m, rec.val_rmse_y_m,
                 rec.val_direction_accuracy, rec.samples_per_s, rec.seconds);
    if (progress.end_epoch) progress.end_epoch(rec);
  }
  if (stopping && meta.best_epoch > 0) copy_weights(best, net);
  meta.finished = true;
  net->eval();
  return net;
}

}  // namespace trifuse::learned
