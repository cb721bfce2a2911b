// The files of a benchmark run (metrics.json, predictions.csv, run.yaml) and its printed table.
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>

#include <Eigen/Core>
#include <opencv2/core/version.hpp>
#include <sys/utsname.h>
#include <unistd.h>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include "trifuse/core/atomic_file.hpp"
#include "trifuse/core/build_info.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/eval/bench.hpp"
#include "trifuse/eval/report.hpp"

#if TRIFUSE_HAS_GEOMETRY
#include "trifuse/geometry/geometry_estimators.hpp"
#endif

namespace trifuse::eval {

namespace fs = std::filesystem;

namespace {

YAML::Node machine_node() {
  YAML::Node m;
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) == 0) m["hostname"] = std::string(host);
  m["cores"] = std::thread::hardware_concurrency();
  struct utsname u {};
  if (::uname(&u) == 0) m["os"] = std::string(u.sysname) + " " + u.release + " " + u.machine;
  return m;
}

YAML::Node libraries_node() {
  YAML::Node l;
  l["eigen"] = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
               std::to_string(EIGEN_MINOR_VERSION);
  l["opencv"] = CV_VERSION;
#if TRIFUSE_HAS_GEOMETRY
  for (const auto& kv : geometry::geometry_library_versions()) l[kv.first] = kv.second;
#endif
  return l;
}

std::string run_yaml(const ExperimentConfig& cfg, const BenchResult& r) {
  YAML::Node n;
  n["experiment"] = cfg.name;
  n["source"] = cfg.source;
  n["overrides"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& o : cfg.overrides) n["overrides"].push_back(o);
  n["seed"] = cfg.seed;
  n["trifuse"]["version"] = build_info::kVersion;
  n["trifuse"]["git_revision"] = build_info::kGitRevision;
  n["trifuse"]["build_type"] = build_info::kBuildType;
  n["trifuse"]["compiler"] = build_info::kCompiler;
  n["trifuse"]["with_geometry"] = build_info::kWithGeometry;
  n["trifuse"]["with_torch"] = build_info::kWithTorch;
  n["libraries"] = libraries_node();
  n["machine"] = machine_node();
  n["threads"] = r.threads;
  n["wall_s"] = r.wall_s;
  for (const auto& kv : r.dataset_dirs) n["datasets"][kv.first] = kv.second;
  n["fits"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& f : r.fits) {
    YAML::Node fn;
    fn["estimator"] = f.estimator;
    fn["type"] = f.type;
    fn["protocol"] = f.protocol;
    fn["train_observations"] = f.train_observations;
    fn["fit_s"] = f.fit_s;
    fn["cloned"] = f.cloned;
    n["fits"].push_back(fn);
  }
  YAML::Node resolved = config::to_yaml(cfg);
  n["config"] = resolved;
  return "# trifuse bench: the fully resolved experiment and where it ran\n" + config::dump(n) + "\n";
}

std::string fmt(double v, int prec) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(prec);
  s << v;
  return s.str();
}

const ResultRow* find(const BenchResult& r, const std::string& est, const std::string& proto, const std::string& cond) {
  for (const auto& row : r.results)
    if (row.estimator == est && row.protocol == proto && row.condition == cond) return &row;
  return nullptr;
}

std::string pad(const std::string& s, std::size_t w) { return s.size() >= w ? s : s + std::string(w - s.size(), ' '); }
std::string lpad(const std::string& s, std::size_t w) { return s.size() >= w ? s : std::string(w - s.size(), ' ') + s; }

}  // namespace

void write_bench_outputs(const std::string& dir, const ExperimentConfig& cfg, const BenchResult& r,
                         const FigureMaker& figures) {
  fs::path out = fs::path(dir).lexically_normal();
  if (out.filename().empty()) out = out.parent_path();
  const fs::path staging = out.string() + ".partial";
  restore_interrupted_replace(out.string());
  std::error_code ec;
  fs::remove_all(staging, ec);
  fs::create_directories(staging, ec);
  if (ec) throw DataError(staging.string() + ": cannot create (" + ec.message() + ")");
  write_file_atomically((staging / "metrics.json").string(), metrics_json(cfg.name, r.results));
  write_file_atomically((staging / "predictions.csv").string(), predictions_csv(r.predictions));
  write_file_atomically((staging / "run.yaml").string(), run_yaml(cfg, r));
  const std::vector<std::string> made = figures ? figures(staging.string()) : std::vector<std::string>{};
  write_file_atomically((staging / "report.md").string(), report_markdown(cfg, r, made));
  replace_directory(staging.string(), out.string());
}

FigureMaker script_figure_maker(const std::string& script) {
  return [script](const std::string& staging) {
    const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string cmd = python + " '" + script + "' '" + staging + "' 2>&1";
    std::vector<std::string> names;
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) return names;
    std::string out;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    const int status = ::pclose(p);
    if (status != 0) {
      spdlog::warn("figures: {} failed (status {}); report.md has no figures:\n{}", script, status, out);
      return names;
    }
    std::istringstream lines(out);
    for (std::string l; std::getline(lines, l);)
      if (l.size() > 4 && l.compare(l.size() - 4, 4, ".png") == 0) names.push_back(l);
    return names;
  };
}

std::string comparison_table(const BenchResult& r) {
  std::vector<std::string> protocols, estimators;
  for (const auto& row : r.results) {
    if (std::find(protocols.begin(), protocols.end(), row.protocol) == protocols.end()) protocols.push_back(row.protocol);
    if (std::find(estimators.begin(), estimators.end(), row.estimator) == estimators.end())
      estimators.push_back(row.estimator);
  }
  std::ostringstream s;
  for (const auto& proto : protocols) {
    s << "\nprotocol " << proto << " (position RMSE in m over valid estimates; valid = share of test observations)\n";
    s << pad("estimator", 26) << lpad("valid", 7) << lpad("rmse_all", 10) << lpad("rmse_near", 10) << lpad("rmse_far", 10)
      << lpad("px_rmse", 9) << lpad("py_rmse", 9) << lpad("d_acc", 7) << lpad("cov95", 7) << lpad("ms_med", 8) << "\n";
    for (const auto& est : estimators) {
      const ResultRow* all = find(r, est, proto, "all");
      if (!all) continue;
      const ResultRow* near = find(r, est, proto, "near");
      const ResultRow* far = find(r, est, proto, "far");
      s << pad(est, 26) << lpad(fmt(all->valid_fraction, 3), 7) << lpad(fmt(all->position_rmse_m, 4), 10)
        << lpad(near ? fmt(near->position_rmse_m, 4) : "-", 10) << lpad(far ? fmt(far->position_rmse_m, 4) : "-", 10)
        << lpad(fmt(all->px.rmse, 4), 9) << lpad(fmt(all->py.rmse, 4), 9) << lpad(fmt(all->direction_accuracy, 3), 7)
        << lpad(fmt(all->coverage95, 3), 7) << lpad(fmt(all->latency_median_ms, 3), 8) << "\n";
    }
  }
  return s.str();
}

}  // namespace trifuse::eval
