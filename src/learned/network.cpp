// OAPFM/OAPFEM and the assembled network (NETWORK.md, "OAPFM and OAPFEM", "Variants").
#include "learned/network.hpp"

#include <mutex>

#include <ATen/CPUGeneratorImpl.h>

#include "learned/cost_recorder.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/core/splitmix.hpp"

namespace trifuse::learned {

FusionHeadImpl::FusionHeadImpl(int in, const HeadConfig& cfg) {
  layers_ = register_module("layers", torch::nn::Sequential());
  for (const int out : cfg.channels) {
    layers_->push_back(ConvBn(ConvBnSpec{in, out, 1, 1, 1, false, true, true}));
    in = out;
  }
  dropout_ = cfg.dropout;
  dropout_generator_ = at::make_generator<at::CPUGeneratorImpl>(0);
  fc_ = register_module("fc", torch::nn::Linear(in, 3));
}

void FusionHeadImpl::seed_dropout(std::uint64_t seed) {
  std::lock_guard<std::mutex> lock(dropout_generator_.mutex());
  dropout_generator_.set_current_seed(seed);
}

torch::Tensor FusionHeadImpl::forward(const torch::Tensor& feature) {
  torch::Tensor h;
  {
    CostScope scope("layers");
    h = layers_->forward(feature.view({feature.size(0), feature.size(1), 1, 1})).flatten(1);
  }
  CostScope scope("fc");
  if (is_training() && dropout_ > 0) {
    // Inverted dropout, as torch::nn::Dropout: keep with probability 1 - p, scale by 1 / (1 - p).
    const torch::Tensor keep = torch::bernoulli(torch::full_like(h, 1.0 - dropout_), dropout_generator_);
    h = h * keep / (1.0 - dropout_);
  }
  return torch::sigmoid(counted_linear(fc_, h));
}

LateCombinationImpl::LateCombinationImpl(int branches) {
  logits_ = register_parameter("logits", torch::zeros({branches, 3}));
}

torch::Tensor LateCombinationImpl::forward(const std::vector<torch::Tensor>& predictions) {
  const torch::Tensor w = torch::softmax(logits_, 0);  // branches x 3, each column sums to 1
  torch::Tensor out = predictions[0] * w[0];
  for (std::size_t i = 1; i < predictions.size(); ++i) out = out + predictions[i] * w[static_cast<std::int64_t>(i)];
  return out;
}

TrimodalNetImpl::TrimodalNetImpl(const NetworkConfig& cfg) : cfg_(cfg) {
  const auto problems = cfg.validate();
  if (!problems.empty()) {
    std::vector<std::string> lines;
    for (const auto& p : problems) lines.push_back(p.to_string());
    throw ConfigError(lines);
  }
  int image_features = 0, pressure_features = 0;
  if (cfg.uses_image()) {
    oafem_ = register_module("oafem", Oafem(cfg.image_channels(), cfg.oafem));
    image_features = cfg.oafem.feature_channels + cfg.range_features();
  }
  if (cfg.uses_pressure()) {
    pfem_ = register_module("pfem", Pfem(cfg.input.pressure_ports, cfg.pfem, cfg.pressure_encoder));
    pressure_features = pfem_->feature_channels();
  }
  if (cfg.fusion == Fusion::kFeature) {
    oapfem_ = register_module("oapfem", FusionHead(image_features + pressure_features, cfg.head));
  } else {
    oafem_head_ = register_module("oafem_head", FusionHead(image_features, cfg.head));
    pfem_head_ = register_module("pfem_head", FusionHead(pressure_features, cfg.head));
    late_ = register_module("late_combination", LateCombination(2));
  }
}

std::vector<std::string> TrimodalNetImpl::module_names() const {
  std::vector<std::string> names;
  for (const auto& item : named_children()) names.push_back(item.key());
  return names;
}

TrimodalNet make_trimodal_net(const NetworkConfig& cfg, std::uint64_t seed) {
  static std::mutex global_generator;
  const std::lock_guard<std::mutex> lock(global_generator);
  torch::manual_seed(seed);
  return TrimodalNet(cfg);
}

void TrimodalNetImpl::seed_dropout(std::uint64_t seed) {
  std::uint64_t stream = 0;
  for (FusionHead* head : {&oapfem_, &oafem_head_, &pfem_head_})
    if (*head) (*head)->seed_dropout(splitmix64(seed + ++stream));
}

torch::Tensor TrimodalNetImpl::forward(const NetworkBatch& batch) {
  torch::Tensor image_feature, pressure_feature;
  if (oafem_) {
    if (!batch.image.defined() || batch.image.dim() != 4 || batch.image.size(1) != cfg_.image_channels())
      throw ModelError("network: expected an image batch B x " + std::to_string(cfg_.image_channels()) + " x N x N");
    CostScope scope("oafem");
    image_feature = oafem_(batch.image);
    if (cfg_.uses_range_features()) {
      if (!batch.ranges.defined() || batch.ranges.size(-1) != cfg_.range_features())
        throw ModelError("network: expected range features B x " + std::to_string(cfg_.range_features()));
      image_feature = torch::cat({image_feature, batch.ranges}, 1);
    }
  }
  if (pfem_) {
    if (!batch.pressure.defined() || batch.pressure.dim() != 3 || batch.pressure.size(1) != cfg_.input.pressure_ports)
      throw ModelError("network: expected a pressure batch B x " + std::to_string(cfg_.input.pressure_ports) + " x T");
    CostScope scope("pfem");
    pressure_feature = pfem_(batch.pressure);
  }
  if (oapfem_) {
    CostScope scope("oapfem");
    if (!image_feature.defined()) return oapfem_(pressure_feature);
    if (!pressure_feature.defined()) return oapfem_(image_feature);
    return oapfem_(torch::cat({image_feature, pressure_feature}, 1));  // OAPFM: concat along channels
  }
  std::vector<torch::Tensor> predictions;
  {
    CostScope scope("oafem_head");
    predictions.push_back(oafem_head_(image_feature));
  }
  {
    CostScope scope("pfem_head");
    predictions.push_back(pfem_head_(pressure_feature));
  }
  CostScope scope("late_combination");
  return late_(predictions);
}

NetworkBatch random_batch(const NetworkConfig& cfg, int batch, std::uint64_t seed) {
  auto gen = at::detail::createCPUGenerator(seed);
  NetworkBatch b;
  const std::int64_t n = cfg.input.size_px;
  if (cfg.uses_image()) b.image = torch::rand({batch, cfg.image_channels(), n, n}, gen);
  if (cfg.uses_pressure())
    b.pressure = torch::randn({batch, cfg.input.pressure_ports, cfg.input.pressure_samples}, gen);
  if (cfg.uses_range_features()) {
    const torch::Tensor mask = (torch::rand({batch, cfg.input.rangers}, gen) > 0.3).to(torch::kFloat);
    b.ranges = torch::cat({torch::rand({batch, cfg.input.rangers}, gen) * mask, mask}, 1);
  }
  return b;
}

}  // namespace trifuse::learned
