#include "members.hpp"

#include <cmath>

#include <Eigen/Dense>

#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse::fusion {

namespace {
std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }
std::string describe(const PressureWindowShape& w) {
  return std::to_string(w.samples) + " samples " + std::to_string(w.period_s) + " s apart";
}
}  // namespace

Members::Members(const YAML::Node& list, const EstimatorSpec& spec, const std::string& key) {
  const std::string where = config::location(spec.source, list) + ": " + join(spec.path, key);
  if (!spec.registry) throw ConfigError({where + ": no registry to build members with"});
  if (!list.IsSequence() || list.size() == 0) throw ConfigError({where + ": must be a non-empty list of {type: ...}"});
  memo_ = spec.fit_memo;
  for (std::size_t i = 0; i < list.size(); ++i) {
    list_.push_back(
        spec.registry->create(list[i], *spec.rig, spec.source, join(spec.path, key) + "[" + std::to_string(i) + "]", memo_));
    nodes_.push_back(list[i]);
  }
  // The report, the gate's choices and the saved pipeline tell members apart by name.
  for (std::size_t i = 0; i < list_.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (list_[i]->name() == list_[j]->name())
        throw ConfigError({config::location(spec.source, list[i]) + ": " + join(spec.path, key) + "[" +
                           std::to_string(i) + "]: member name '" + list_[i]->name() + "' is used by " + key + "[" +
                           std::to_string(j) + "] too: give one a `name:`"});
  for (const auto& e : list_)
    if (e->pressure_window() != list_.front()->pressure_window())
      throw ConfigError({where + ": members " + list_.front()->name() + " and " + e->name() +
                         " read different pressure windows (" + describe(list_.front()->pressure_window()) + " vs " +
                         describe(e->pressure_window()) + "); the observation carries one"});
}

PressureWindowShape Members::pressure_window() const {
  return list_.empty() ? PressureWindowShape{} : list_.front()->pressure_window();
}

Members Members::single(const YAML::Node& node, const EstimatorSpec& spec, const std::string& key) {
  const std::string where = config::location(spec.source, node) + ": " + join(spec.path, key);
  if (!spec.registry) throw ConfigError({where + ": no registry to build the member with"});
  if (!node.IsMap()) throw ConfigError({where + ": must be a mapping {type: ...}"});
  Members m;
  m.memo_ = spec.fit_memo;
  m.list_.push_back(spec.registry->create(node, *spec.rig, spec.source, join(spec.path, key), m.memo_));
  m.nodes_.push_back(node);
  return m;
}

Modalities Members::fit_modalities() const {
  Modalities m;
  for (const auto& e : list_) m |= e->fit_modalities();
  return m;
}

void Members::fit(const LabelledSource& train) {
  keys_.assign(list_.size(), std::string());
  for (std::size_t i = 0; i < list_.size(); ++i) {
    if (memo_)
      keys_[i] = memo_->fit(list_[i], nodes_[i], train);
    else
      list_[i]->fit(train);
  }
}

Estimate Members::estimate(std::size_t i, const Observation& obs) {
  if (memo_ && i < keys_.size()) {
    if (auto e = memo_->estimates().find(keys_[i], obs)) {
      recalled_ms_ += e->timings.total_ms;
      return std::move(*e);
    }
  }
  Estimate e = list_[i]->estimate(obs);
  recalled_ms_ += e.timings.recalled_ms;  // a member that is itself a pipeline recalled some
  return e;
}

double Members::take_recalled_ms() {
  const double t = recalled_ms_;
  recalled_ms_ = 0.0;
  return t;
}

void Members::reset() {
  for (auto& e : list_) e->reset();
}

bool Members::clone_into(Members& out) const {
  out.list_.clear();
  out.nodes_ = nodes_;
  out.memo_ = memo_;
  out.keys_ = keys_;
  for (const auto& e : list_) {
    auto c = e->clone();
    if (!c) return false;
    out.list_.push_back(std::move(c));
  }
  return true;
}

std::string invalid_reasons(const std::vector<std::pair<std::string, Estimate>>& results) {
  std::string s;
  for (const auto& [name, e] : results)
    if (!e.valid) s += (s.empty() ? "" : "; ") + name + ": " + e.invalid_reason;
  return s;
}

InvalidReason combined_reason(const std::vector<std::pair<std::string, Estimate>>& results) {
  static const InvalidReason kGravest[] = {InvalidReason::kInternalError, InvalidReason::kBadInput,
                                           InvalidReason::kNotDetected, InvalidReason::kNotReady,
                                           InvalidReason::kMissingModality};
  for (InvalidReason code : kGravest)
    for (const auto& [name, e] : results)
      if (!e.valid && e.reason == code) return code;
  return InvalidReason::kNotDetected;
}

std::array<double, 3> combine_direction(const std::vector<std::array<double, 3>>& probs) {
  std::array<double, 3> p = {1.0, 1.0, 1.0};
  for (const auto& q : probs)
    for (std::size_t k = 0; k < 3; ++k) p[k] *= std::isfinite(q[k]) ? std::max(q[k], 1e-12) : 1.0;
  const double sum = p[0] + p[1] + p[2];
  for (auto& v : p) v /= sum;
  return p;
}

double expected_d(const std::array<double, 3>& p) { return 0.5 * p[1] + p[2]; }


YAML::Node Members::fitted_configs(const std::string& dir) const {
  YAML::Node out(YAML::NodeType::Sequence);
  for (const auto& e : list_) {
    YAML::Node n = e->fitted_config(dir);
    if (!n.IsMap()) return YAML::Node();
    out.push_back(n);
  }
  return out;
}

}  // namespace trifuse::fusion
