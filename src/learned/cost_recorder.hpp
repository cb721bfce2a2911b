// CostRecorder: counts multiply-accumulates as the network's forward pass actually runs, so the
// counts `trifuse info` reports come from the same code as inference, not from a second
// description of the architecture. The layers (layers.hpp) report each op to the active recorder
// of their thread, if any; scopes (the module names) attribute the cost to a module path.
//
// Two conventions (NETWORK.md, "Counting convention"):
// - macs: multiply-adds of convolutions, linear layers and LSTM gates only (biases ignored);
// - flops_ptflops_style: what ptflops counts: macs plus conv/linear bias additions, 2 per element
//   for BatchNorm (affine), 1 per output element of ReLU, 1 per input element of a pooling, and for
//   an LSTM its gate, state and bias terms per step.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace trifuse::learned {

/// Costs of one module path, its children excluded.
struct OpCount {
  std::int64_t macs = 0;
  std::int64_t flops_ptflops_style = 0;
};

/// Collects costs while alive; one active recorder per thread.
class CostRecorder {
 public:
  CostRecorder();
  ~CostRecorder();
  CostRecorder(const CostRecorder&) = delete;
  CostRecorder& operator=(const CostRecorder&) = delete;

  /// The recorder of this thread, or nullptr when nobody counts (the normal case: zero cost).
  static CostRecorder* active();

  void push(const std::string& name);
  void pop();
  /// Adds to the current module path.
  void add(std::int64_t macs, std::int64_t flops_ptflops_style);

  /// Own costs per dotted module path ("oafem.stage1"), in order of first appearance.
  const std::vector<std::pair<std::string, OpCount>>& own() const { return own_; }
  /// Costs of `path` and every path below it ("" sums everything).
  OpCount subtree(const std::string& path) const;

 private:
  std::vector<std::string> stack_;
  std::vector<std::pair<std::string, OpCount>> own_;
  CostRecorder* previous_;
};

/// Names the module whose ops follow, while alive (no effect when no recorder is active).
class CostScope {
 public:
  explicit CostScope(const std::string& name);
  ~CostScope();
  CostScope(const CostScope&) = delete;
  CostScope& operator=(const CostScope&) = delete;

 private:
  CostRecorder* recorder_;
};

}  // namespace trifuse::learned
