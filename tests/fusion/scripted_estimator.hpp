// A scripted member for fusion tests: its answers come from a table keyed by observation time,
// so a test controls exactly what each member says.
#pragma once

#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "trifuse/core/config.hpp"
#include "trifuse/core/estimator_registry.hpp"

namespace trifuse::fusion::testing {

/// What every scripted member says, by member name and then time (rounded to the millisecond).
inline std::map<std::string, std::map<long, Estimate>>& script() {
  static std::map<std::string, std::map<long, Estimate>> s;
  return s;
}

inline long key(double t_s) { return std::lround(t_s * 1000.0); }

inline Estimate valid_at(double x, double y, double sd, std::array<double, 3> p = {1.0 / 3, 1.0 / 3, 1.0 / 3}) {
  Estimate e;
  e.valid = true;
  e.position_world_m = {x, y};
  e.covariance_m2 = Eigen::Matrix2d::Identity() * sd * sd;
  e.direction_prob = p;
  e.d = 0.5 * p[1] + p[2];
  return e;
}

class Scripted : public Estimator {
 public:
  Scripted(std::string name, Modalities needs) : name_(std::move(name)), needs_(needs) {}
  std::string name() const override { return name_; }
  Modalities required() const override { return needs_; }
  std::unique_ptr<Estimator> clone() const override { return std::make_unique<Scripted>(*this); }
  void fit(const LabelledSource& s) override { fitted_ += s.size(); }
  void reset() override { ++resets_; }
  int resets_ = 0;
  std::size_t fitted_ = 0;

 protected:
  Estimate estimate_impl(const Observation& obs) override {
    const auto& mine = script()[name_];
    const auto it = mine.find(key(obs.t_s));
    if (it == mine.end()) return Estimate::invalid("scripted: nothing at this time");
    return it->second;
  }

 private:
  std::string name_;
  Modalities needs_;
};

struct ScriptedOptions {
  std::string needs = "none";  ///< camera | acoustic | pressure | none
  template <class V>
  void fields(V& v) {
    v("needs", needs);
  }
};

/// A registry with the fusion strategies and the "scripted" type.
EstimatorRegistry make_registry();

}  // namespace trifuse::fusion::testing
