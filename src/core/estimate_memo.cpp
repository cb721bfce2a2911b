#include "trifuse/core/estimate_memo.hpp"

namespace trifuse {

void EstimateMemo::record(const std::string& key, const Observation& obs, const Estimate& estimate) {
  if (key.empty()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  made_.insert_or_assign(Id{key, obs.source, obs.t_s}, estimate);
}

std::optional<Estimate> EstimateMemo::find(const std::string& key, const Observation& obs) const {
  if (key.empty()) return std::nullopt;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = made_.find(Id{key, obs.source, obs.t_s});
  if (it == made_.end()) return std::nullopt;
  ++recalled_;
  return it->second;
}

long EstimateMemo::recalled() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return recalled_;
}

}  // namespace trifuse
