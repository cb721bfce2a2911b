#include "trifuse/eval/condition.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "trifuse/core/error.hpp"

namespace trifuse::eval {

namespace {

// Near and far as the paper's table has them: y in {0.70, 0.90} is near, y >= 1.70 far; for
// off-grid positions near is y < 1.3 m (docs/benchmark.md).
constexpr double kNearFarSplitM = 1.3;

double number_after(const std::string& term, std::size_t pos) {
  const std::string rest = term.substr(pos);
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(rest, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != rest.size()) throw std::invalid_argument("'" + term + "': expected a number after the operator");
  return v;
}

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

}  // namespace

std::string row_name(double y_m) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "y%03ld", std::lround(y_m * 100.0));
  return buf;
}

Condition::Term Condition::parse_term(const std::string& t, ConditionThresholds th) {
  if (t == "all") return {Term::kAll};
  if (t == "near") return {Term::kNear};
  if (t == "far") return {Term::kFar};
  if (t == "in_view") return {Term::kInViewGe, th.in_view_min};
  if (t == "out_of_view") return {Term::kOutOfView};
  if (t == "wake") return {Term::kWake, th.wake_rms_ratio};
  if (t == "no_wake") return {Term::kNoWake, th.wake_rms_ratio};
  if (t == "turned") return {Term::kTurned};
  if (starts_with(t, "dir=")) {
    const auto d = parse_direction(t.substr(4));
    if (!d) throw std::invalid_argument("'" + t + "': expected dir=L, dir=S or dir=R");
    return {Term::kDirection, static_cast<double>(static_cast<int>(*d))};
  }
  const std::pair<const char*, Term::Kind> ops[] = {
      {"y<=", Term::kYLe}, {"y>=", Term::kYGe}, {"y<", Term::kYLt}, {"y>", Term::kYGt},
      {"beams>=", Term::kBeamsGe}, {"beams<=", Term::kBeamsLe}, {"beams=", Term::kBeamsEq}, {"in_view>=", Term::kInViewGe}};
  for (const auto& op : ops)
    if (starts_with(t, op.first)) return {op.second, number_after(t, std::string(op.first).size())};
  if (t.size() == 4 && t[0] == 'y' && std::isdigit(static_cast<unsigned char>(t[1])) &&
      std::isdigit(static_cast<unsigned char>(t[2])) && std::isdigit(static_cast<unsigned char>(t[3])))
    return {Term::kRow, std::stoi(t.substr(1)) / 100.0};
  throw std::invalid_argument("unknown condition '" + t +
                              "' (known: all, near, far, rows, yNNN, y<=V, y>=V, beams>=N, beams<=N, beams=N, in_view, "
                              "in_view>=F, out_of_view, wake, no_wake, dir=L, dir=S, dir=R, turned; join with '&')");
}

Condition Condition::parse(const std::string& text, ConditionThresholds th) {
  Condition c;
  c.name_ = text;
  std::size_t start = 0;
  try {
    while (true) {
      const std::size_t amp = text.find('&', start);
      const std::string term = text.substr(start, amp == std::string::npos ? std::string::npos : amp - start);
      if (term.empty()) throw std::invalid_argument("'" + text + "': empty term");
      c.terms_.push_back(parse_term(term, th));
      if (amp == std::string::npos) break;
      start = amp + 1;
    }
  } catch (const std::invalid_argument& e) {
    throw ConfigError({std::string("condition ") + e.what()});
  }
  return c;
}

std::string Condition::check(const std::string& text) {
  if (text == "rows") return "";
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.problems().empty() ? "invalid condition" : e.problems().front();
  }
  return "";
}

std::vector<Condition> Condition::expand(const std::vector<std::string>& names, const std::vector<double>& row_ys_m,
                                         ConditionThresholds th) {
  std::vector<Condition> out;
  for (const auto& n : names) {
    if (n == "rows") {
      for (double y : row_ys_m) out.push_back(parse(row_name(y), th));
    } else {
      out.push_back(parse(n, th));
    }
  }
  return out;
}

bool Condition::matches(const ConditionInput& in) const {
  for (const auto& t : terms_) {
    bool ok = true;
    switch (t.kind) {
      case Term::kAll: break;
      case Term::kNear: ok = in.truth_y_m < kNearFarSplitM; break;
      case Term::kFar: ok = in.truth_y_m >= kNearFarSplitM; break;
      case Term::kRow: ok = std::abs(in.truth_y_m - t.value) < 0.005; break;
      case Term::kYLe: ok = in.truth_y_m <= t.value + 1e-9; break;
      case Term::kYGe: ok = in.truth_y_m >= t.value - 1e-9; break;
      case Term::kYLt: ok = in.truth_y_m < t.value; break;
      case Term::kYGt: ok = in.truth_y_m > t.value; break;
      case Term::kBeamsGe: ok = in.beams_seeing >= t.value; break;
      case Term::kBeamsLe: ok = in.beams_seeing <= t.value; break;
      case Term::kBeamsEq: ok = in.beams_seeing == static_cast<int>(t.value); break;
      case Term::kInViewGe: ok = in.in_view >= t.value; break;
      case Term::kOutOfView: ok = in.in_view <= 0.0; break;
      case Term::kWake: ok = in.wake_ratio >= t.value; break;
      case Term::kNoWake: ok = !(in.wake_ratio >= t.value); break;
      case Term::kDirection: ok = static_cast<int>(in.truth_direction) == static_cast<int>(t.value); break;
      case Term::kTurned: ok = in.truth_direction != Direction::kStraight; break;
    }
    if (!ok) return false;
  }
  return true;
}

}  // namespace trifuse::eval
