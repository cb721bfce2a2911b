#include "trifuse/eval/fusion_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <spdlog/fmt/fmt.h>

namespace trifuse::eval {

namespace {

// The member names of a fusion node (nested strategies count by their own name).
std::vector<std::string> members_of(const YAML::Node& node) {
  const YAML::Node n = saved_estimator_view(node);
  std::vector<std::string> out;
  if (!n.IsMap()) return out;
  if (n["members"] && n["members"].IsSequence())
    for (const auto& m : n["members"]) out.push_back(estimator_name(m));
  if (n["member"] && n["member"].IsMap()) out.push_back(estimator_name(n["member"]));
  return out;
}

using Key = std::tuple<std::string, std::string, std::size_t>;  // protocol, case, frame

double error_m(const Prediction& p) { return std::hypot(p.estimate.position_world_m.x() - p.truth.x_m, p.estimate.position_world_m.y() - p.truth.y_m); }

struct Stats {
  std::size_t n = 0, valid = 0;
  double sq = 0;
  double rmse() const { return valid ? std::sqrt(sq / valid) : NAN; }
  double share() const { return n ? static_cast<double>(valid) / n : NAN; }
};

std::string num(double v, int prec = 3) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, prec) : "n/a"; }

}  // namespace

std::string fusion_vs_members_markdown(const ExperimentConfig& cfg, const BenchResult& r) {
  std::set<std::string> benchmarked;
  for (const auto& p : r.predictions) benchmarked.insert(p.estimator);
  std::map<std::string, const Prediction*> by;  // estimator|protocol|case|frame
  const auto key = [](const std::string& e, const Prediction& p) {
    return e + "|" + p.protocol + "|" + p.case_id + "|" + std::to_string(p.frame);
  };
  for (const auto& p : r.predictions) by[key(p.estimator, p)] = &p;
  std::ostringstream s;
  for (const auto& node : cfg.estimators) {
    const std::string fused = estimator_name(node);
    std::vector<std::string> members;
    for (const auto& m : members_of(node))
      if (benchmarked.count(m) && m != fused) members.push_back(m);
    if (members.empty() || !benchmarked.count(fused)) continue;
    std::map<std::string, std::map<std::string, Stats>> st;  // protocol -> estimator -> stats
    for (const auto& p : r.predictions) {
      if (p.estimator != fused && std::find(members.begin(), members.end(), p.estimator) == members.end()) continue;
      Stats& x = st[p.protocol][p.estimator];
      ++x.n;
      if (p.estimate.valid) {
        ++x.valid;
        x.sq += error_m(p) * error_m(p);
      }
    }
    s << "### " << fused << " against its members\n\n";
    for (auto& [protocol, m] : st) {
      std::string best;
      for (const auto& e : members)
        if (m[e].share() >= 0.5 && (best.empty() || m[e].rmse() < m[best].rmse())) best = e;
      s << "- " << protocol << ": " << fused << " RMSE " << num(m[fused].rmse()) << " m, valid " << num(m[fused].share());
      for (const auto& e : members) s << "; " << e << " " << num(m[e].rmse()) << " m, valid " << num(m[e].share());
      if (best.empty()) {
        s << ". No member is valid on half of the observations.\n";
        continue;
      }
      Stats same;  // the pipeline where the best member answered
      for (const auto& p : r.predictions)
        if (p.estimator == best && p.protocol == protocol && p.estimate.valid) {
          const auto it = by.find(key(fused, p));
          if (it == by.end()) continue;
          ++same.n;
          if (it->second->estimate.valid) {
            ++same.valid;
            same.sq += error_m(*it->second) * error_m(*it->second);
          }
        }
      const bool holds = m[fused].rmse() <= m[best].rmse();
      s << ". Best member (valid on at least half): " << best << ". " << (holds ? "The pipeline is at least as good" : "The pipeline is worse")
        << ". Over the " << same.n << " observations where " << best << " is valid, " << fused << " has RMSE "
        << num(same.rmse()) << " m against " << num(m[best].rmse()) << " m";
      if (!holds)
        s << (same.rmse() <= m[best].rmse() ? ": like for like it is no worse; its higher overall RMSE comes from the "
                                               "observations it answers that " + best + " does not"
                                             : ": the combination itself is worse there (a member it trusts too much)");
      s << ".\n";
    }
    s << "\n";
  }
  const std::string body = s.str();
  return body.empty() ? "" : "## Fusion against its members (condition all)\n\n" + body;
}

}  // namespace trifuse::eval
