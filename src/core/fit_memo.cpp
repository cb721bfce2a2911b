#include "trifuse/core/fit_memo.hpp"

#include "trifuse/core/config.hpp"

namespace trifuse {

namespace {

// The node's content, independent of its style (block or flow), key order and anchors, so that
// `- type: x` in a list and `{type: x}` among a pipeline's members are one configuration.
void canonical(const YAML::Node& n, std::string& out) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      std::map<std::string, YAML::Node> sorted;
      for (const auto& kv : n) sorted.emplace(kv.first.IsScalar() ? kv.first.Scalar() : config::dump(kv.first), kv.second);
      out += '{';
      for (const auto& [k, v] : sorted) {
        out += std::to_string(k.size()) + ':' + k + '=';
        canonical(v, out);
        out += ';';
      }
      out += '}';
      break;
    }
    case YAML::NodeType::Sequence:
      out += '[';
      for (const auto& v : n) {
        canonical(v, out);
        out += ';';
      }
      out += ']';
      break;
    case YAML::NodeType::Scalar:
      out += std::to_string(n.Scalar().size()) + '"' + n.Scalar();
      break;
    default:
      out += '~';
  }
}

}  // namespace

std::string FitMemo::fit(std::unique_ptr<Estimator>& estimator, const YAML::Node& node, const LabelledSource& train) {
  const std::string data = train.content_key();
  if (data.empty()) {
    estimator->fit(train);
    return {};
  }
  std::string key;
  canonical(node, key);
  key += "\n--- trained on ---\n" + data;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = fitted_.find(key); it != fitted_.end()) {
      if (auto copy = it->second->clone()) {
        estimator = std::move(copy);
        ++reused_;
        return key;
      }
    }
  }
  // Fitted without the lock: a pipeline's fit comes back here for its members.
  estimator->fit(train);
  auto copy = estimator->clone();
  std::lock_guard<std::mutex> lock(mutex_);
  if (copy) fitted_.emplace(key, std::move(copy));
  return key;
}

int FitMemo::reused() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reused_;
}

}  // namespace trifuse
