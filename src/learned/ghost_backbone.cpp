// OAFEM: the modified G-GhostNet of the paper (NETWORK.md, "OAFEM").
#include "learned/cost_recorder.hpp"
#include "learned/network.hpp"

namespace trifuse::learned {

BlockImpl::BlockImpl(int in, int out, int stride, int group_width) {
  const int w = out;  // bottleneck ratio 1
  a_ = register_module("a", ConvBn(ConvBnSpec{in, w, 1, 1, 1, false, true, true}));
  b_ = register_module("b", ConvBn(ConvBnSpec{w, w, 3, stride, w / std::min(w, group_width), false, true, true}));
  c_ = register_module("c", ConvBn(ConvBnSpec{w, out, 1, 1, 1, false, true, false}));
  if (stride != 1 || in != out)
    shortcut_ = register_module("shortcut", ConvBn(ConvBnSpec{in, out, 1, stride, 1, false, true, false}));
}

torch::Tensor BlockImpl::forward(const torch::Tensor& x) {
  torch::Tensor y = c_(b_(a_(x)));
  y = y + (shortcut_ ? shortcut_(x) : x);
  return counted_relu(y);
}

GhostStageImpl::GhostStageImpl(int in, const GhostStageConfig& stage, const OafemConfig& oafem)
    : split_(ghost_split(stage, oafem)) {
  const int C = stage.out_channels, r = split_.intrinsic, c = split_.cheap;
  base_ = register_module("base", Block(in, C, 2, stage.group_width));
  intrinsic_ = register_module("intrinsic", torch::nn::ModuleList());
  for (int i = 0; i < stage.intrinsic_blocks; ++i) intrinsic_->push_back(Block(r, r, 1, split_.intrinsic_group_width));
  cheap_ = register_module("cheap", ConvBn(ConvBnSpec{c, c, 1, 1, 1, false, true, false}));
  const int mix_in = C + stage.intrinsic_blocks * r;
  mix_reduce_ = register_module("mix_reduce", ConvBn(ConvBnSpec{mix_in, c, 1, 1, 1, false, true, true}));
  mix_out_ = register_module("mix_out", ConvBn(ConvBnSpec{c, c, 1, 1, 1, false, true, false}));
  if (oafem.end_block) end_ = register_module("end", Block(C, C, 1, stage.group_width));
}

torch::Tensor GhostStageImpl::forward(const torch::Tensor& x) {
  const torch::Tensor x0 = base_(x);
  std::vector<torch::Tensor> mixed{x0};
  torch::Tensor e = x0.narrow(1, 0, split_.intrinsic);
  for (const auto& block : *intrinsic_) {
    e = block->as<BlockImpl>()->forward(e);
    mixed.push_back(e);
  }
  const torch::Tensor m = mix_out_(mix_reduce_(counted_global_pool(torch::cat(mixed, 1))));
  const torch::Tensor cheap = counted_relu(cheap_(x0.narrow(1, split_.intrinsic, split_.cheap)) + m);
  torch::Tensor out = torch::cat({e, cheap}, 1);
  return end_ ? end_(out) : out;
}

OafemHeadImpl::OafemHeadImpl(int in, int hidden, int out) {
  hidden_ = register_module("hidden", ConvBn(ConvBnSpec{in, hidden, 1, 1, 1, true, false, true}));
  out_ = register_module("out", ConvBn(ConvBnSpec{hidden, out, 1, 1, 1, true, false, false}));
}

torch::Tensor OafemHeadImpl::forward(const torch::Tensor& x) {
  return out_(hidden_(counted_global_pool(x))).flatten(1);
}

OafemImpl::OafemImpl(int in_channels, const OafemConfig& cfg) {
  stem_ = register_module("stem", ConvBn(ConvBnSpec{in_channels, cfg.stem_channels, 3, 2, 1, false, true, true}));
  int in = cfg.stem_channels;
  for (std::size_t i = 0; i < cfg.stages.size(); ++i) {
    stages_.push_back(register_module("stage" + std::to_string(i + 1), GhostStage(in, cfg.stages[i], cfg)));
    in = cfg.stages[i].out_channels;
  }
  conv5_ = register_module("conv5", ConvBn(ConvBnSpec{in, cfg.conv5_channels, 1, 1, 1, false, true, true}));
  head_ = register_module("head", OafemHead(cfg.conv5_channels, cfg.head_hidden_channels, cfg.feature_channels));
}

torch::Tensor OafemImpl::forward(const torch::Tensor& image) {
  torch::Tensor x;
  {
    CostScope scope("stem");
    x = stem_(image);
  }
  for (std::size_t i = 0; i < stages_.size(); ++i) {
    CostScope scope("stage" + std::to_string(i + 1));
    x = stages_[i](x);
  }
  {
    CostScope scope("conv5");
    x = conv5_(x);
  }
  CostScope scope("head");
  return head_(x);
}

}  // namespace trifuse::learned
