#include "trifuse/eval/seed_spread.hpp"

#include <cmath>
#include <map>
#include <regex>
#include <sstream>

#include <spdlog/fmt/fmt.h>

namespace trifuse::eval {

namespace {

struct Spread {
  int seeds = 0;
  double mean = NAN, sd = NAN, min = NAN, max = NAN;
};

Spread spread_of(const std::vector<double>& v) {
  Spread s;
  std::vector<double> ok;
  for (double x : v)
    if (std::isfinite(x)) ok.push_back(x);
  s.seeds = static_cast<int>(ok.size());
  if (ok.empty()) return s;
  double sum = 0, sq = 0;
  s.min = s.max = ok[0];
  for (double x : ok) {
    sum += x;
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
  }
  s.mean = sum / ok.size();
  for (double x : ok) sq += (x - s.mean) * (x - s.mean);
  s.sd = ok.size() > 1 ? std::sqrt(sq / (ok.size() - 1)) : NAN;
  return s;
}

std::string num(double v, int prec = 4) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, prec) : "n/a"; }

// [protocol][group] -> the spread of one metric in `condition`.
using Table = std::map<std::string, std::map<std::string, Spread>>;

Table tabulate(const BenchResult& r, const std::string& condition, double ResultRow::*metric) {
  std::map<std::string, std::map<std::string, std::vector<double>>> values;
  for (const auto& row : r.results)
    if (row.condition == condition) values[row.protocol][seed_group(row.estimator)].push_back(row.*metric);
  Table t;
  for (const auto& [p, groups] : values)
    for (const auto& [g, v] : groups) t[p][g] = spread_of(v);
  return t;
}

std::string verdict(const std::string& a, const Spread& sa, const std::string& b, const Spread& sb) {
  if (!std::isfinite(sa.mean) || !std::isfinite(sb.mean)) return a + " <= " + b + ": n/a (no result)";
  const double d = sb.mean - sa.mean;
  const double spread = std::hypot(std::isfinite(sa.sd) ? sa.sd : 0.0, std::isfinite(sb.sd) ? sb.sd : 0.0);
  const std::string numbers = fmt::format("({} vs {} m, seed spread {} m)", num(sa.mean), num(sb.mean), num(spread));
  if (d >= 0) return a + " <= " + b + ": holds" + (d < spread ? ", but within the seed spread " : " ") + numbers;
  return a + " <= " + b + (-d < spread ? ": reversed within the seed spread (a tie) " : ": reversed ") + numbers;
}

}  // namespace

std::string seed_group(const std::string& name) {
  static const std::regex suffix("_s[0-9]+$");
  return std::regex_replace(name, suffix, "");
}

std::string seed_spread_markdown(const BenchResult& r, const ReportOptions& o) {
  const Table rmse = tabulate(r, o.ordering_condition, &ResultRow::position_rmse_m);
  const Table dir = tabulate(r, o.ordering_condition, &ResultRow::direction_accuracy);
  bool several = false;
  for (const auto& [p, groups] : rmse)
    for (const auto& [g, s] : groups) several = several || s.seeds > 1;
  if (!several && o.orderings.empty()) return "";
  std::ostringstream s;
  s << "## Spread over seeds (condition " << o.ordering_condition << ")\n\nEstimators named `<name>_s<N>` are one "
    << "estimator trained with seed N; position RMSE [m] and direction accuracy as mean +- SD over the seeds, with "
    << "the range.\n\n";
  for (const auto& [p, groups] : rmse) {
    s << "### " << p << "\n\n| estimator | seeds | position RMSE | range | direction accuracy | range |\n"
      << "|---|---|---|---|---|---|\n";
    for (const auto& [g, sp] : groups) {
      const Spread& d = dir.at(p).at(g);
      s << "| " << g << " | " << sp.seeds << " | " << num(sp.mean) << " +- " << num(sp.sd) << " | " << num(sp.min)
        << " .. " << num(sp.max) << " | " << num(d.mean, 3) << " +- " << num(d.sd, 3) << " | " << num(d.min, 3)
        << " .. " << num(d.max, 3) << " |\n";
    }
    s << "\n";
    for (const auto& chain : o.orderings)
      for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
        const auto& g = rmse.at(p);
        const Spread none;
        const auto get = [&](const std::string& n) { return g.count(n) ? g.at(n) : none; };
        s << "- " << verdict(chain[i], get(chain[i]), chain[i + 1], get(chain[i + 1])) << "\n";
      }
    if (!o.orderings.empty()) s << "\n";
  }
  return s.str();
}

}  // namespace trifuse::eval
