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
    std::unique_lock<std::mutex> lock(mutex_);
    // The same fit under way on another thread: wait for it, then take a clone of it.
    finished_.wait(lock, [&] { return in_flight_.count(key) == 0; });
    if (const auto it = fitted_.find(key); it != fitted_.end()) {
      if (auto copy = it->second->clone()) {
        estimator = std::move(copy);
        ++reused_;
        return key;
      }
    }
    in_flight_.insert(key);
  }
  // Fitted without the lock: a pipeline's fit comes back here for its members.
  std::unique_ptr<Estimator> copy;
  try {
    estimator->fit(train);
    copy = estimator->clone();
  } catch (...) {
    settle(key, nullptr);
    throw;
  }
  settle(key, std::move(copy));
  return key;
}

void FitMemo::settle(const std::string& key, std::unique_ptr<Estimator> fitted) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (fitted) fitted_.emplace(key, std::move(fitted));
    in_flight_.erase(key);
  }
  finished_.notify_all();
}

int FitMemo::reused() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reused_;
}

}  // namespace trifuse
