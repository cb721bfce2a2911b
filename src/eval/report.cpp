#include "trifuse/eval/report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "trifuse/core/build_info.hpp"
#include "trifuse/eval/fusion_report.hpp"
#include "trifuse/eval/seed_spread.hpp"

namespace trifuse::eval {

namespace {

// A share of the test observations below which an estimator cannot "win" a condition.
constexpr double kMinValidToWin = 0.5;

std::string f(double v, int prec = 4) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(prec);
  s << v;
  return s.str();
}

std::vector<std::string> ordered(const BenchResult& r, std::string ResultRow::*field) {
  std::vector<std::string> out;
  for (const auto& row : r.results)
    if (std::find(out.begin(), out.end(), row.*field) == out.end()) out.push_back(row.*field);
  return out;
}

const ResultRow* find(const BenchResult& r, const std::string& e, const std::string& p, const std::string& c) {
  for (const auto& row : r.results)
    if (row.estimator == e && row.protocol == p && row.condition == c) return &row;
  return nullptr;
}

const ResultRow* best(const BenchResult& r, const std::string& p, const std::string& c) {
  const ResultRow* b = nullptr;
  for (const auto& row : r.results) {
    if (row.protocol != p || row.condition != c || !(row.valid_fraction >= kMinValidToWin)) continue;
    if (!std::isfinite(row.position_rmse_m)) continue;
    if (!b || row.position_rmse_m < b->position_rmse_m) b = &row;
  }
  return b;
}

bool is_row(const std::string& c) { return c.size() == 4 && c[0] == 'y' && std::isdigit(static_cast<unsigned char>(c[1])); }

void what_was_run(std::ostringstream& s, const ExperimentConfig& cfg, const BenchResult& r) {
  s << "## What was run\n\n";
  s << "- Experiment `" << cfg.name << "` from `" << cfg.source << "`";
  for (const auto& o : cfg.overrides) s << ", `--set " << o << "`";
  s << "; seed " << cfg.seed << "; " << build_info::version_line() << "; "
    << r.threads << " test worker(s); " << f(r.wall_s, 1) << " s in all.\n";
  for (const auto& kv : r.dataset_dirs) s << "- Dataset `" << kv.first << "`: `" << kv.second << "`.\n";
  std::map<std::string, std::size_t> train, test;
  for (const auto& fit : r.fits) train[fit.protocol] = fit.train_observations;
  for (const auto& p : r.predictions)
    if (!r.fits.empty() && p.estimator == r.fits.front().estimator) ++test[p.protocol];
  for (const auto& p : ordered(r, &ResultRow::protocol))
    s << "- Protocol `" << p << "`: " << train[p] << " training and " << test[p] << " test observations.\n";
  s << "- Estimators:";
  std::set<std::string> seen;
  for (const auto& fit : r.fits)
    if (seen.insert(fit.estimator).second) s << " `" << fit.estimator << "` (" << fit.type << ", fitted in " << f(fit.fit_s, 1) << " s)";
  s << ".\n\n";
}

void comparison(std::ostringstream& s, const BenchResult& r) {
  const auto conditions = ordered(r, &ResultRow::condition);
  s << "## Comparison\n\nPosition RMSE in metres over the valid estimates, with the share of valid estimates in "
       "brackets.\n\n";
  for (const auto& p : ordered(r, &ResultRow::protocol)) {
    s << "### " << p << "\n\n| estimator |";
    for (const auto& c : conditions) s << " " << c << " |";
    s << "\n|---|";
    for (std::size_t i = 0; i < conditions.size(); ++i) s << "---|";
    s << "\n";
    for (const auto& e : ordered(r, &ResultRow::estimator)) {
      s << "| " << e << " |";
      for (const auto& c : conditions) {
        const ResultRow* row = find(r, e, p, c);
        s << " " << (row ? f(row->position_rmse_m, 3) + " (" + f(row->valid_fraction, 2) + ")" : "") << " |";
      }
      s << "\n";
    }
    s << "\n";
  }
}

void statistical_results(std::ostringstream& s, const BenchResult& r) {
  s << "## Statistical results (the paper's Table \"Statistical Results\")\n\nRMSE and SD of the error in the paper's "
       "normalized units (p_x / 2 m, p_y / 4 m, d in {0, 0.5, 1}); coverage95 and the Cramer-Rao ratio where they "
       "apply.\n\n";
  for (const auto& p : ordered(r, &ResultRow::protocol)) {
    s << "### " << p << "\n\n| estimator | condition | valid | p_x RMSE | p_x SD | p_y RMSE | p_y SD | d RMSE | d SD | "
         "coverage95 | RMSE / CRLB |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& e : ordered(r, &ResultRow::estimator))
      for (const char* c : {"near", "far", "all"}) {
        const ResultRow* row = find(r, e, p, c);
        if (!row) continue;
        s << "| " << e << " | " << c << " | " << f(row->valid_fraction, 3) << " | " << f(row->px.rmse, 5) << " | "
          << f(row->px.sd, 5) << " | " << f(row->py.rmse, 5) << " | " << f(row->py.sd, 5) << " | " << f(row->d.rmse, 5)
          << " | " << f(row->d.sd, 5) << " | " << f(row->coverage95, 3) << " | "
          << (row->rmse_over_crlb ? f(*row->rmse_over_crlb, 2) : "n/a") << " |\n";
      }
    s << "\n";
  }
}

void direction_tables(std::ostringstream& s, const BenchResult& r) {
  s << "## Direction (the paper's tables of d)\n\nd classified by the paper's thresholds (<= 0.25 left, >= 0.75 "
       "right), condition `all`. Mean, lower and upper extrema of the estimated d per true action.\n\n";
  const char* actions[] = {"Turn Left", "Move Straight", "Turn Right"};
  for (const auto& p : ordered(r, &ResultRow::protocol)) {
    s << "### " << p << "\n\n| estimator | accuracy | action | precision | recall | mean d | lower | upper |\n"
         "|---|---|---|---|---|---|---|---|\n";
    for (const auto& e : ordered(r, &ResultRow::estimator)) {
      const ResultRow* row = find(r, e, p, "all");
      if (!row) continue;
      for (std::size_t k = 0; k < 3; ++k)
        s << "| " << (k == 0 ? e : "") << " | " << (k == 0 ? f(row->direction_accuracy, 3) : "") << " | " << actions[k]
          << " | " << f(row->precision[k], 3) << " | " << f(row->recall[k], 3) << " | " << f(row->d_by_action[k].mean, 5)
          << " | " << f(row->d_by_action[k].min, 5) << " | " << f(row->d_by_action[k].max, 5) << " |\n";
    }
    s << "\n";
  }
}

}  // namespace

std::string report_answer(const BenchResult& r) {
  std::ostringstream s;
  for (const auto& p : ordered(r, &ResultRow::protocol)) {
    s << "Under `" << p << "`";
    bool any = false;
    for (const char* c : {"near", "far", "all"}) {
      const ResultRow* b = best(r, p, c);
      if (!b) continue;
      s << (any ? "; " : ": ") << c << ", `" << b->estimator << "` (" << f(b->position_rmse_m, 3) << " m RMSE, valid on "
        << f(100.0 * b->valid_fraction, 0) << " %)";
      any = true;
    }
    std::vector<std::string> rows, others;
    for (const auto& c : ordered(r, &ResultRow::condition)) {
      const ResultRow* b = best(r, p, c);
      if (!b || c == "near" || c == "far" || c == "all") continue;
      (is_row(c) ? rows : others)
          .push_back(c + " `" + b->estimator + "` " + f(b->position_rmse_m, 3) + " m (" + f(100.0 * b->valid_fraction, 0) + " %)");
    }
    if (!rows.empty()) {
      s << "; per row:";
      for (std::size_t i = 0; i < rows.size(); ++i) s << (i ? "," : "") << " " << rows[i];
    }
    if (!others.empty()) {
      s << "; by what the sensors could see:";
      for (std::size_t i = 0; i < others.size(); ++i) s << (i ? "," : "") << " " << others[i];
    }
    if (!any) s << ": no estimator is valid on half of any condition";
    s << ". ";
  }
  s << "\"Best\" is the lowest position RMSE among the estimators valid on at least "
    << static_cast<int>(kMinValidToWin * 100) << " % of the condition's test observations; where an estimator is "
    << "valid less often, its RMSE is over the few estimates it dared, and the comparison table shows both.";
  return s.str();
}

std::string report_markdown(const ExperimentConfig& cfg, const BenchResult& r, const std::vector<std::string>& figures) {
  std::ostringstream s;
  s << "# Benchmark `" << cfg.name << "`\n\n";
  what_was_run(s, cfg, r);
  s << "## The answer\n\n" << report_answer(r) << "\n\n";
  comparison(s, r);
  statistical_results(s, r);
  direction_tables(s, r);
  s << fusion_vs_members_markdown(cfg, r);
  s << seed_spread_markdown(r, cfg.report);
  if (!cfg.report.notes.empty()) {
    s << "## Notes from the experiment file\n\n";
    for (const auto& note : cfg.report.notes) s << "- " << note << "\n";
    s << "\n";
  }
  if (!figures.empty()) {
    s << "## Figures\n\n";
    for (const auto& fig : figures) s << "![" << fig << "](figures/" << fig << ")\n\n";
  }
  s << "## Notes\n\n- n/a: the metric cannot apply (no valid estimate in the condition; the Cramer-Rao bound is "
       "computed for range-only estimators only, over observations where at least two beams that see the target "
       "returned an echo).\n- metrics.json holds every number here and more (confusion matrices, latency, "
       "internal errors); predictions.csv every estimate. docs/benchmark.md defines them.\n";
  return s.str();
}

}  // namespace trifuse::eval
