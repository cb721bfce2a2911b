// PFEM: the pressure features (NETWORK.md, "PFEM"), and Baseline 1's pure 1-D CNN.
#include "learned/cost_recorder.hpp"
#include "learned/network.hpp"

namespace trifuse::learned {

PfemImpl::PfemImpl(int ports, const PfemConfig& cfg, PressureEncoder encoder) {
  conv_ = register_module("conv", torch::nn::Sequential());
  int in = ports;
  for (const int out : cfg.conv_channels) {
    conv_->push_back(Conv1dBn(ConvBnSpec{in, out, cfg.kernel_size, 1, 1, false, true, true}));
    in = out;
  }
  if (encoder == PressureEncoder::kCnnBilstm) {
    bilstm_ = register_module("bilstm", torch::nn::LSTM(torch::nn::LSTMOptions(in, cfg.lstm_hidden)
                                                            .num_layers(cfg.lstm_layers)
                                                            .batch_first(true)
                                                            .bidirectional(true)));
    features_ = 2 * cfg.lstm_hidden;
  } else {
    projection_ = register_module("projection", torch::nn::Linear(in, cfg.cnn_feature_channels));
    features_ = cfg.cnn_feature_channels;
  }
}

torch::Tensor PfemImpl::forward(const torch::Tensor& pressure) {
  torch::Tensor h;
  {
    CostScope scope("conv");
    h = conv_->forward(pressure);  // B x C x T
  }
  if (bilstm_) {
    CostScope scope("bilstm");
    const torch::Tensor hn = counted_lstm_final_hidden(bilstm_, h.transpose(1, 2).contiguous());
    // The last layer's forward and backward final states: rows 2 (layers - 1) and 2 layers - 1.
    const std::int64_t last = hn.size(0) - 2;
    return torch::cat({hn[last], hn[last + 1]}, 1);
  }
  CostScope scope("projection");
  return counted_relu(counted_linear(projection_, counted_global_pool(h).flatten(1)));
}

}  // namespace trifuse::learned
