// The paper's tri-modal network in LibTorch (NETWORK.md): OAFEM (a modified G-GhostNet), PFEM
// (Conv1d layers and a BiLSTM, or a pure 1-D CNN), OAPFM/OAPFEM (concat, 1x1 convs, FC, sigmoid),
// and the late-fusion variant. Every width comes from NetworkConfig. Private to src/learned.
#pragma once

#include <cstdint>
#include <string>

#include <torch/nn.h>

#include "learned/layers.hpp"
#include "trifuse/learned/network_config.hpp"

namespace trifuse::learned {

/// The RegNetX bottleneck of the G-Ghost reference: 1x1, grouped 3x3 (stride s), 1x1, with an
/// identity or projection shortcut and a ReLU after the sum (bottleneck ratio 1, no SE).
class BlockImpl : public torch::nn::Module {
 public:
  BlockImpl(int in, int out, int stride, int group_width);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  ConvBn a_{nullptr}, b_{nullptr}, c_{nullptr}, shortcut_{nullptr};
};
TORCH_MODULE(Block);

/// A G-Ghost stage: base Block (stride 2), intrinsic Blocks on the first r channels, the cheap
/// 1x1 conv on the other c, the mix (pooled concat of every intermediate -> c, added to the cheap
/// output), and the concat [last intrinsic, cheap]; optionally the reference's end Block.
class GhostStageImpl : public torch::nn::Module {
 public:
  GhostStageImpl(int in, const GhostStageConfig& stage, const OafemConfig& oafem);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  GhostSplit split_;
  Block base_{nullptr}, end_{nullptr};
  torch::nn::ModuleList intrinsic_;
  ConvBn cheap_{nullptr}, mix_reduce_{nullptr}, mix_out_{nullptr};
};
TORCH_MODULE(GhostStage);

/// OAFEM's head: global pool, 1x1 conv with bias and ReLU, 1x1 conv with bias -> the OAF.
class OafemHeadImpl : public torch::nn::Module {
 public:
  OafemHeadImpl(int in, int hidden, int out);
  torch::Tensor forward(const torch::Tensor& x);  ///< B x out

 private:
  ConvBn hidden_{nullptr}, out_{nullptr};
};
TORCH_MODULE(OafemHead);

/// OAFEM: stem, stages, conv5, head. Input B x (3|4) x N x N; output B x feature_channels.
class OafemImpl : public torch::nn::Module {
 public:
  OafemImpl(int in_channels, const OafemConfig& cfg);
  torch::Tensor forward(const torch::Tensor& image);

 private:
  ConvBn stem_{nullptr}, conv5_{nullptr};
  std::vector<GhostStage> stages_;
  OafemHead head_{nullptr};
};
TORCH_MODULE(Oafem);

/// PFEM: Conv1d layers, then the BiLSTM's final hidden states of both directions (cnn_bilstm) or
/// a temporal average pool and a linear layer with ReLU (cnn, Baseline 1). Input B x ports x T.
class PfemImpl : public torch::nn::Module {
 public:
  PfemImpl(int ports, const PfemConfig& cfg, PressureEncoder encoder);
  torch::Tensor forward(const torch::Tensor& pressure);
  int feature_channels() const { return features_; }

 private:
  torch::nn::Sequential conv_;
  torch::nn::LSTM bilstm_{nullptr};
  torch::nn::Linear projection_{nullptr};
  int features_ = 0;
};
TORCH_MODULE(Pfem);

/// OAPFEM (and each branch's head under late fusion): 1x1 convs with BN and ReLU over the fused
/// feature, dropout, FC to 3, sigmoid: (p_xn, p_yn, d) in [0, 1]. The dropout draws from the
/// head's own generator, not LibTorch's global one, so trainings side by side stay reproducible.
class FusionHeadImpl : public torch::nn::Module {
 public:
  FusionHeadImpl(int in, const HeadConfig& cfg);
  torch::Tensor forward(const torch::Tensor& feature);  ///< B x in -> B x 3
  /// Restarts the dropout's generator at `seed` (the trainer does it at each epoch).
  void seed_dropout(std::uint64_t seed);

 private:
  torch::nn::Sequential layers_;
  double dropout_ = 0.0;
  at::Generator dropout_generator_;
  torch::nn::Linear fc_{nullptr};
};
TORCH_MODULE(FusionHead);

/// Late fusion's combination: per state, a softmax-weighted mean of the branch predictions.
class LateCombinationImpl : public torch::nn::Module {
 public:
  explicit LateCombinationImpl(int branches);
  torch::Tensor forward(const std::vector<torch::Tensor>& predictions);

 private:
  torch::Tensor logits_;  ///< branches x 3
};
TORCH_MODULE(LateCombination);

/// One batch of network inputs; the tensors a variant does not use may be undefined.
struct NetworkBatch {
  torch::Tensor image;     ///< B x image_channels x N x N, float in [0, 1]
  torch::Tensor pressure;  ///< B x ports x samples, scaled relative pressure
  torch::Tensor ranges;    ///< B x 2 rangers: scaled range (0 when invalid), then the masks
};

/// The whole network. Top-level modules (the names `trifuse info` reports): oafem, pfem, oapfem
/// (feature fusion); oafem, pfem, oafem_head, pfem_head, late_combination (late fusion).
class TrimodalNetImpl : public torch::nn::Module {
 public:
  explicit TrimodalNetImpl(const NetworkConfig& cfg);
  torch::Tensor forward(const NetworkBatch& batch);  ///< B x 3 in [0, 1]
  const NetworkConfig& config() const { return cfg_; }
  /// Top-level module names, in forward order.
  std::vector<std::string> module_names() const;
  /// Restarts every head's dropout generator from `seed` (a different stream per head).
  void seed_dropout(std::uint64_t seed);

 private:
  NetworkConfig cfg_;
  Oafem oafem_{nullptr};
  Pfem pfem_{nullptr};
  FusionHead oapfem_{nullptr}, oafem_head_{nullptr}, pfem_head_{nullptr};
  LateCombination late_{nullptr};
};
TORCH_MODULE(TrimodalNet);

/// A network whose weights are initialized from `seed`. Module constructors draw from LibTorch's
/// global generator; every network the library builds is built here, under one lock, so that
/// trainings side by side initialize exactly as they would alone.
TrimodalNet make_trimodal_net(const NetworkConfig& cfg, std::uint64_t seed);

/// A batch of `batch` random inputs shaped for `cfg` (uniform image, normal pressure, random
/// ranges and masks), drawn from a generator seeded with `seed`.
NetworkBatch random_batch(const NetworkConfig& cfg, int batch, std::uint64_t seed);

}  // namespace trifuse::learned
