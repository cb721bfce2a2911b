// The network's leaf layers (LibTorch), each reporting its cost to the active CostRecorder:
// Conv2d / Conv1d with optional BatchNorm and ReLU, and the counted pooling, ReLU, linear and LSTM
// helpers. Private to src/learned (LibTorch headers stay out of the public headers).
#pragma once

#include <torch/nn.h>

namespace trifuse::learned {

/// Options of a ConvBn layer: a convolution, then BatchNorm and ReLU when asked.
struct ConvBnSpec {
  int in = 1, out = 1, kernel = 1, stride = 1, groups = 1;
  bool bias = false;  ///< conv bias (layers without BN)
  bool bn = true;
  bool relu = true;
};

/// Conv2d (same padding) [+ BatchNorm2d] [+ ReLU].
class ConvBnImpl : public torch::nn::Module {
 public:
  explicit ConvBnImpl(const ConvBnSpec& spec);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  ConvBnSpec spec_;
  torch::nn::Conv2d conv_{nullptr};
  torch::nn::BatchNorm2d bn_{nullptr};
};
TORCH_MODULE(ConvBn);

/// Conv1d (same padding, stride 1) [+ BatchNorm1d] [+ ReLU].
class Conv1dBnImpl : public torch::nn::Module {
 public:
  explicit Conv1dBnImpl(const ConvBnSpec& spec);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  ConvBnSpec spec_;
  torch::nn::Conv1d conv_{nullptr};
  torch::nn::BatchNorm1d bn_{nullptr};
};
TORCH_MODULE(Conv1dBn);

/// ReLU, counted.
torch::Tensor counted_relu(const torch::Tensor& x);
/// Global average pool over every dimension after the channels (keeps them as size 1), counted.
torch::Tensor counted_global_pool(const torch::Tensor& x);
/// A linear layer, counted.
torch::Tensor counted_linear(torch::nn::Linear& layer, const torch::Tensor& x);
/// A batch-first LSTM; returns its final hidden states (layers * directions, batch, hidden), counted.
torch::Tensor counted_lstm_final_hidden(torch::nn::LSTM& lstm, const torch::Tensor& x_btc);

}  // namespace trifuse::learned
