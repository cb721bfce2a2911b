#include "trifuse/learned/network_summary.hpp"

#include <torch/optim.h>

#include <algorithm>
#include <chrono>

#include <ATen/Parallel.h>
#include <c10/core/InferenceMode.h>

#include "learned/cost_recorder.hpp"
#include "learned/network.hpp"

namespace trifuse::learned {

namespace {

std::int64_t count_params(const torch::nn::Module& m) {
  std::int64_t n = 0;
  for (const auto& p : m.parameters()) n += p.numel();
  return n;
}

/// The costs of module path `path` ("oafem", "oafem.stage1") of `net` from a finished recording.
ModuleCost cost_of(const std::string& path, const torch::nn::Module& module, const CostRecorder& rec) {
  const OpCount c = rec.subtree(path);
  return {path, count_params(module), c.macs, c.flops_ptflops_style};
}

}  // namespace

NetworkSummary summarize_network(const NetworkConfig& cfg) {
  torch::NoGradGuard no_grad;
  TrimodalNet net = make_trimodal_net(cfg, 0);
  net->eval();
  const NetworkBatch batch = random_batch(cfg, 1, 1);
  CostRecorder rec;
  net->forward(batch);

  NetworkSummary s;
  s.input_px = cfg.input.size_px;
  for (const auto& child : net->named_children()) {
    s.modules.push_back(cost_of(child.key(), *child.value(), rec));
    for (const auto& grandchild : child.value()->named_children())
      s.submodules.push_back(cost_of(child.key() + "." + grandchild.key(), *grandchild.value(), rec));
  }
  const OpCount all = rec.subtree("");
  s.total = {"total", count_params(*net), all.macs, all.flops_ptflops_style};
  return s;
}

struct LatencyProbe::Impl {
  TrimodalNet net{nullptr};
  NetworkBatch batch;
};

LatencyProbe::LatencyProbe(const NetworkConfig& cfg, int threads) : impl_(std::make_unique<Impl>()) {
  if (threads > 0) at::set_num_threads(threads);
  impl_->net = make_trimodal_net(cfg, 0);
  impl_->net->eval();
  impl_->batch = random_batch(cfg, 1, 1);
}

LatencyProbe::~LatencyProbe() = default;

void LatencyProbe::run_once() {
  c10::InferenceMode guard;
  const torch::Tensor y = impl_->net->forward(impl_->batch);
  (void)y.data_ptr<float>();
}

struct TrainingStepProbe::Impl {
  TrimodalNet net{nullptr};
  NetworkBatch batch;
  torch::Tensor target;
  std::unique_ptr<torch::optim::SGD> optimizer;
};

TrainingStepProbe::TrainingStepProbe(const NetworkConfig& cfg, int batch, int threads)
    : impl_(std::make_unique<Impl>()) {
  if (threads > 0) at::set_num_threads(threads);
  impl_->net = make_trimodal_net(cfg, 0);
  impl_->net->train();
  impl_->batch = random_batch(cfg, batch, 1);
  impl_->target = torch::rand({batch, 3});
  impl_->optimizer = std::make_unique<torch::optim::SGD>(impl_->net->parameters(),
                                                         torch::optim::SGDOptions(0.01).momentum(0.9).weight_decay(1e-4));
}

TrainingStepProbe::~TrainingStepProbe() = default;

void TrainingStepProbe::run_step() {
  const torch::Tensor loss = torch::smooth_l1_loss(impl_->net->forward(impl_->batch), impl_->target);
  impl_->optimizer->zero_grad();
  loss.backward();
  impl_->optimizer->step();
}

LatencyStats measure_latency(const NetworkConfig& cfg, int threads, int runs, int warmup) {
  LatencyProbe probe(cfg, threads);
  for (int i = 0; i < warmup; ++i) probe.run_once();
  std::vector<double> ms;
  for (int i = 0; i < std::max(runs, 1); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    probe.run_once();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  LatencyStats s;
  const std::size_t n = ms.size();
  s.median_ms = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  s.min_ms = ms.front();
  s.max_ms = ms.back();
  s.runs = static_cast<int>(n);
  s.threads = at::get_num_threads();
  return s;
}

}  // namespace trifuse::learned
