#include "learned/layers.hpp"

#include "learned/cost_recorder.hpp"

namespace trifuse::learned {

namespace {

/// A convolution's cost: every output element takes in/groups * kernel multiply-adds.
void record_conv(const torch::Tensor& y, const ConvBnSpec& s, int kernel_elements) {
  auto* r = CostRecorder::active();
  if (!r) return;
  const std::int64_t macs = y.numel() * (s.in / s.groups) * kernel_elements;
  r->add(macs, macs + (s.bias ? y.numel() : 0));
}

void record_bn(const torch::Tensor& x) {
  if (auto* r = CostRecorder::active()) r->add(0, 2 * x.numel());
}

}  // namespace

ConvBnImpl::ConvBnImpl(const ConvBnSpec& spec) : spec_(spec) {
  conv_ = register_module("conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(spec.in, spec.out, spec.kernel)
                                                        .stride(spec.stride)
                                                        .padding(spec.kernel / 2)
                                                        .groups(spec.groups)
                                                        .bias(spec.bias)));
  if (spec.bn) bn_ = register_module("bn", torch::nn::BatchNorm2d(spec.out));
}

torch::Tensor ConvBnImpl::forward(const torch::Tensor& x) {
  torch::Tensor y = conv_(x);
  record_conv(y, spec_, spec_.kernel * spec_.kernel);
  if (spec_.bn) {
    record_bn(y);
    y = bn_(y);
  }
  return spec_.relu ? counted_relu(y) : y;
}

Conv1dBnImpl::Conv1dBnImpl(const ConvBnSpec& spec) : spec_(spec) {
  conv_ = register_module("conv", torch::nn::Conv1d(torch::nn::Conv1dOptions(spec.in, spec.out, spec.kernel)
                                                        .stride(1)
                                                        .padding(spec.kernel / 2)
                                                        .groups(spec.groups)
                                                        .bias(spec.bias)));
  if (spec.bn) bn_ = register_module("bn", torch::nn::BatchNorm1d(spec.out));
}

torch::Tensor Conv1dBnImpl::forward(const torch::Tensor& x) {
  torch::Tensor y = conv_(x);
  record_conv(y, spec_, spec_.kernel);
  if (spec_.bn) {
    record_bn(y);
    y = bn_(y);
  }
  return spec_.relu ? counted_relu(y) : y;
}

torch::Tensor counted_relu(const torch::Tensor& x) {
  torch::Tensor y = torch::relu(x);
  if (auto* r = CostRecorder::active()) r->add(0, y.numel());
  return y;
}

torch::Tensor counted_global_pool(const torch::Tensor& x) {
  if (auto* r = CostRecorder::active()) r->add(0, x.numel());
  std::vector<std::int64_t> dims;
  for (std::int64_t d = 2; d < x.dim(); ++d) dims.push_back(d);
  return x.mean(dims, /*keepdim=*/true);
}

torch::Tensor counted_linear(torch::nn::Linear& layer, const torch::Tensor& x) {
  torch::Tensor y = layer(x);
  if (auto* r = CostRecorder::active()) {
    const std::int64_t macs = x.numel() * y.size(-1);
    r->add(macs, macs + (layer->options.bias() ? y.numel() : 0));
  }
  return y;
}

torch::Tensor counted_lstm_final_hidden(torch::nn::LSTM& lstm, const torch::Tensor& x_btc) {
  auto out = lstm(x_btc);
  if (auto* r = CostRecorder::active()) {
    const auto& o = lstm->options;
    const std::int64_t steps = x_btc.size(0) * x_btc.size(1) * (o.bidirectional() ? 2 : 1);
    const std::int64_t h = o.hidden_size();
    std::int64_t macs = 0, flops = 0;
    for (std::int64_t layer = 0; layer < o.num_layers(); ++layer) {
      const std::int64_t in = layer == 0 ? o.input_size() : h * (o.bidirectional() ? 2 : 1);
      const std::int64_t gates = 4 * h * in + 4 * h * h;  // W_ih x + W_hh h for the four gates
      macs += gates;
      // ptflops: the gate products, 4h gate sums, 3h for the cell state, 3h for the output,
      // and both bias vectors.
      flops += gates + 4 * h + 3 * h + 3 * h + (o.bias() ? 8 * h : 0);
    }
    r->add(macs * steps, flops * steps);
  }
  return std::get<0>(std::get<1>(out));
}

}  // namespace trifuse::learned
