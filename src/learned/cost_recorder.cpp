#include "learned/cost_recorder.hpp"

namespace trifuse::learned {

namespace {
thread_local CostRecorder* g_active = nullptr;
}

CostRecorder::CostRecorder() : previous_(g_active) { g_active = this; }
CostRecorder::~CostRecorder() { g_active = previous_; }
CostRecorder* CostRecorder::active() { return g_active; }

void CostRecorder::push(const std::string& name) { stack_.push_back(name); }
void CostRecorder::pop() {
  if (!stack_.empty()) stack_.pop_back();
}

void CostRecorder::add(std::int64_t macs, std::int64_t flops_ptflops_style) {
  std::string path;
  for (const auto& s : stack_) path += (path.empty() ? "" : ".") + s;
  for (auto& [p, c] : own_)
    if (p == path) {
      c.macs += macs;
      c.flops_ptflops_style += flops_ptflops_style;
      return;
    }
  own_.push_back({path, {macs, flops_ptflops_style}});
}

OpCount CostRecorder::subtree(const std::string& path) const {
  OpCount total;
  for (const auto& [p, c] : own_) {
    const bool below = path.empty() || p == path || (p.size() > path.size() && p.compare(0, path.size(), path) == 0 &&
                                                     p[path.size()] == '.');
    if (!below) continue;
    total.macs += c.macs;
    total.flops_ptflops_style += c.flops_ptflops_style;
  }
  return total;
}

CostScope::CostScope(const std::string& name) : recorder_(CostRecorder::active()) {
  if (recorder_) recorder_->push(name);
}
CostScope::~CostScope() {
  if (recorder_) recorder_->pop();
}

}  // namespace trifuse::learned
