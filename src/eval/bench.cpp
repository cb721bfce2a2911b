#include "trifuse/eval/bench.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include <spdlog/spdlog.h>

#include "trifuse/core/error.hpp"
#include "trifuse/core/thread_budget.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/data/dataset_source.hpp"
#include "trifuse/eval/builtin_estimators.hpp"
#include "trifuse/eval/case_noise.hpp"
#include "trifuse/eval/condition.hpp"
#include "trifuse/eval/dataset_cache.hpp"
#include "trifuse/eval/protocol.hpp"
#include "trifuse/eval/visibility.hpp"
#include "eval/fitting.hpp"

namespace trifuse::eval {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Runs job(j, t) for every j in [0, jobs) on `threads` threads t (the caller's is t = 0), each
// taking the next job when done with one. After the first exception no new job starts; it is
// rethrown once all threads are back.
void on_threads(std::size_t jobs, std::size_t threads, const std::function<void(std::size_t, std::size_t)>& job) {
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto work = [&](std::size_t t) {
    try {
      for (std::size_t j = next++; j < jobs; j = next++) job(j, t);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = jobs;
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// Every estimator of the config, fitted on `split`, once per worker.
struct Fleet {
  std::vector<std::vector<std::unique_ptr<Estimator>>> by_worker;  // [worker][estimator]
  std::vector<unsigned char> range_only;  // not vector<bool>: fits side by side fill their own slots
  std::vector<std::string> names;
  std::shared_ptr<FitMemo> memo;
  std::vector<std::string> keys;  // each estimator's fit key; empty: its estimates are not shared
};

// One protocol of the experiment, split and ready to fit.
struct PlannedProtocol {
  const ProtocolSpec* spec;
  const OpenDataset* train;  // the dataset it fits on
  const OpenDataset* test;   // the dataset it tests on (the same one unless cross-dataset)
  Split split;
};

// A fleet with a slot per estimator and worker, and one memo for the protocol: a pipeline's
// member configured like an estimator of the list is cloned from its fit (FitMemo), so the
// classical members fit once, not once per pipeline.
Fleet empty_fleet(std::size_t estimators, int workers) {
  Fleet f;
  f.memo = std::make_shared<FitMemo>();
  f.by_worker.resize(static_cast<std::size_t>(workers));
  for (auto& w : f.by_worker) w.resize(estimators);
  f.range_only.resize(estimators);
  f.names.resize(estimators);
  f.keys.resize(estimators);
  return f;
}

// Fits estimator i of the config, built from `node` (its own copy of estimators[i]), for protocol
// q into its slots of `f`, once per worker (clones). Estimators on the test data's rig: a
// cross-domain test moves the head, not the sensors.
FitRecord fit_into(const ExperimentConfig& cfg, const YAML::Node& node, const PlannedProtocol& q, std::size_t i,
                   const BenchProgress& progress, Fleet& f) {
  const EstimatorRegistry& registry = builtin_registry();
  const SensorRig& rig = q.test->reader->header().rig;
  const std::string path = "estimators[" + std::to_string(i) + "]", protocol = q.spec->result_name();
  auto first = registry.create(node, rig, cfg.source, path, f.memo);
  const YAML::Node config = saved_estimator_view(node);
  const std::string type = config["type"] && config["type"].IsScalar() ? config["type"].Scalar() : "";
  FitRecord rec{first->name(), type, protocol, q.split.train_count()};
  if (!node["type"] && node["file"])
    spdlog::warn("{} ({}) is a saved estimator: it keeps what it was fitted on when saved, not {}'s training split, "
                 "so test frames it was fitted on make it look better than it is",
                 first->name(), node["file"].Scalar(), protocol);
  const auto t0 = Clock::now();
  if (progress.begin) progress.begin("fit " + first->name() + " (" + protocol + ")", q.split.train_count());
  const std::string key = fit_one(first, node, *f.memo, *q.train, q.split, progress);
  f.keys[i] = cfg.eval.share_member_estimates ? key : std::string();
  if (progress.end) progress.end();
  for (std::size_t w = 1; w < f.by_worker.size(); ++w) {
    auto copy = first->clone();
    if (!copy) {
      rec.cloned = false;
      copy = registry.create(node, rig, cfg.source, path);
      fit_one(*copy, *q.train, q.split, BenchProgress{});
    }
    f.by_worker[w][i] = std::move(copy);
  }
  rec.fit_s = seconds_since(t0);
  f.range_only[i] = first->required() == Modalities(Modality::kAcoustic);
  f.names[i] = first->name();
  f.by_worker[0][i] = std::move(first);
  return rec;
}

// Every protocol's fleet. Up to parallel_fits fits (0: up to `threads`) run at once, each on its
// share of the threads (its ThreadBudget: a training's LibTorch threads), taken estimator by
// estimator across the protocols, so that one estimator's trainings for two protocols run side by
// side; one progress bar counts them. A pipeline whose member is being fitted on another thread
// waits for it (FitMemo). The fit records keep the protocols' and the list's order.
std::vector<Fleet> build_fleets(const ExperimentConfig& cfg, const std::vector<PlannedProtocol>& plan, int threads,
                                const BenchProgress& progress, std::vector<FitRecord>& fits) {
  const std::size_t n = cfg.estimators.size(), protocols = plan.size(), jobs = n * protocols;
  const int limit = cfg.parallel_fits > 0 ? std::min(cfg.parallel_fits, threads) : threads;
  const std::size_t side = std::min(jobs, static_cast<std::size_t>(std::max(1, limit)));
  std::vector<Fleet> fleets;
  for (std::size_t k = 0; k < protocols; ++k) fleets.push_back(empty_fleet(n, threads));
  std::vector<FitRecord> records(jobs);  // [protocol * n + estimator]
  // yaml-cpp nodes are not safe to read from two threads at once: each job builds from its own
  // deep copy, made here before any thread starts.
  std::vector<YAML::Node> nodes;
  for (std::size_t j = 0; j < jobs; ++j) nodes.push_back(YAML::Clone(cfg.estimators[j / protocols]));
  auto fit = [&](std::size_t job, const BenchProgress& p) {
    const std::size_t i = job / protocols, k = job % protocols;
    records[k * n + i] = fit_into(cfg, nodes[job], plan[k], i, p, fleets[k]);
  };
  if (side <= 1) {
    for (std::size_t k = 0; k < protocols; ++k)
      for (std::size_t i = 0; i < n; ++i) fit(i * protocols + k, progress);
  } else {
    if (progress.begin)
      progress.begin("fit " + std::to_string(n) + " estimator(s) x " + std::to_string(protocols) + " protocol(s), " +
                         std::to_string(side) + " at a time",
                     jobs);
    const int share = std::max(1, threads / static_cast<int>(side));
    on_threads(jobs, side, [&](std::size_t j, std::size_t) {
      const std::string label = plan[j % protocols].spec->result_name() + "/" + estimator_name(nodes[j]) + ": ";
      const ThreadBudgetScope budget(share, label);
      fit(j, BenchProgress{});
      if (progress.tick) progress.tick(1);
    });
    if (progress.end) progress.end();
  }
  fits.insert(fits.end(), records.begin(), records.end());
  return fleets;
}

// Runs every estimator of `worker` on one test case, in time order, after a reset. Each estimate
// is recorded in the fleet's EstimateMemo, where a later pipeline's member fitted like it finds it.
std::vector<std::vector<Prediction>> run_case(std::vector<std::unique_ptr<Estimator>>& worker, const Fleet& fleet,
                                              const OpenDataset& d, const CaseFrames& cf, const std::string& protocol,
                                              const EvalOptions& eval, const BenchProgress& progress) {
  const data::CaseReader& cr = d.cases[cf.case_index];
  const CaseNoise& noise = d.noise[cf.case_index];
  const SensorRig& rig = d.reader->header().rig;
  for (auto& e : worker) e->reset();
  std::vector<std::vector<Prediction>> out(worker.size());
  const Modalities all = Modalities::all();
  for (std::size_t frame : cf.frames) {
    // One observation per pressure-window shape the estimators ask for (usually one).
    std::map<PressureWindowShape, Observation> by_window;
    for (const auto& e : worker)
      if (!by_window.count(e->pressure_window()))
        by_window.emplace(e->pressure_window(), cr.observation(frame, observation_options(*e, all)));
    // Eval's own measurements (wake ratio, CRLB) read the default window, decoded without images
    // when no estimator asked for it.
    const PressureWindowShape eval_window{};
    if (!by_window.count(eval_window)) {
      data::ObservationOptions numeric;
      numeric.load_images = numeric.camera = false;
      by_window.emplace(eval_window, cr.observation(frame, numeric));
    }
    const Observation& obs = by_window.at(eval_window);
    Prediction base;
    base.protocol = protocol;
    base.case_id = cr.id();
    base.frame = frame;
    base.t_s = obs.t_s;
    base.truth = cr.truth_at(obs.t_s);
    const std::vector<int> beams = beams_seeing(rig, eval.envelope, base.truth);
    base.beams_seeing = static_cast<int>(beams.size());
    base.in_view = in_view_fraction(rig, eval.envelope, base.truth);
    base.wake_ratio = obs.pressure ? wake_rms_ratio(*obs.pressure, noise) : std::nan("");
    if (obs.ranges) base.crlb_m = range_crlb_m(rig, base.truth, beams, *obs.ranges, noise);
    for (std::size_t e = 0; e < worker.size(); ++e) {
      Prediction p = base;
      p.estimator = worker[e]->name();
      const Observation& seen = by_window.at(worker[e]->pressure_window());
      p.estimate = worker[e]->estimate(seen);
      fleet.memo->estimates().record(fleet.keys[e], seen, p.estimate);
      p.estimate.timings.stages_ms.clear();
      out[e].push_back(std::move(p));
    }
    if (progress.tick) progress.tick(1);
  }
  return out;
}

// The test split on `workers` threads, each estimate on eval.latency_threads of its own;
// predictions in estimator, case, frame order.
std::vector<Prediction> run_test(Fleet& fleet, const OpenDataset& d, const Split& split, const std::string& protocol,
                                 const EvalOptions& eval, const BenchProgress& progress) {
  const std::size_t n_cases = split.test.size();
  std::vector<std::vector<std::vector<Prediction>>> by_case(n_cases);
  on_threads(n_cases, fleet.by_worker.size(), [&](std::size_t i, std::size_t w) {
    const ThreadBudgetScope budget(eval.latency_threads, "");  // what one estimate() may use
    by_case[i] = run_case(fleet.by_worker[w], fleet, d, split.test[i], protocol, eval, progress);
  });
  std::vector<Prediction> out;
  for (std::size_t e = 0; e < fleet.names.size(); ++e)
    for (auto& c : by_case)
      for (auto& p : c[e]) out.push_back(std::move(p));
  return out;
}

std::vector<double> row_ys(const std::vector<Prediction>& preds) {
  std::set<long> cm;
  for (const auto& p : preds) cm.insert(std::lround(p.truth.y_m * 100.0));
  std::vector<double> ys;
  if (cm.size() > 12) return ys;  // off-grid data: no rows (docs/benchmark.md)
  for (long v : cm) ys.push_back(static_cast<double>(v) / 100.0);
  return ys;
}

void add_results(BenchResult& r, const std::vector<Prediction>& preds, const Fleet& fleet, const std::string& protocol,
                 const ExperimentConfig& cfg) {
  const ConditionThresholds th{cfg.eval.in_view_min, cfg.eval.wake_rms_ratio};
  const auto conditions = Condition::expand(cfg.conditions, row_ys(preds), th);
  for (std::size_t e = 0; e < fleet.names.size(); ++e) {
    for (const auto& c : conditions) {
      std::vector<const Prediction*> rows;
      for (const auto& p : preds)
        if (p.estimator == fleet.names[e] && c.matches(p.condition_input())) rows.push_back(&p);
      r.results.push_back(compute_result(fleet.names[e], protocol, c.name(), rows, fleet.range_only[e]));
    }
  }
}

// Keeps only the test cases named in `ids`; records which of them the split tests.
void keep_cases(Split& split, const OpenDataset& test, const std::vector<std::string>& ids, std::set<std::string>& tested) {
  std::vector<CaseFrames> kept;
  for (auto& cf : split.test) {
    const std::string id = test.cases[cf.case_index].id();
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) continue;
    tested.insert(id);
    kept.push_back(std::move(cf));
  }
  split.test = std::move(kept);
}

void check_cases_tested(const ExperimentConfig& cfg, const std::vector<std::string>& ids,
                        const std::set<std::string>& tested) {
  std::vector<std::string> problems;
  for (const auto& id : ids)
    if (!tested.count(id))
      problems.push_back(cfg.source + ": case " + id + " is in no test split of the protocol(s) run");
  if (!problems.empty()) throw ConfigError(problems);
}

}  // namespace

BenchResult run_bench(const ExperimentConfig& cfg, const BenchOptions& options, const BenchProgress& progress) {
  const auto t0 = Clock::now();
  BenchResult result;
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  result.threads = options.threads > 0 ? options.threads : cfg.threads > 0 ? cfg.threads : static_cast<int>(hw);
  DatasetCacheOptions cache{options.cache_dir.empty() ? cfg.cache_dir : options.cache_dir, options.refresh, result.threads};

  // Build every estimator once on the paper rig before any long work, so that a bad option
  // fails in a second, not after the simulation.
  for (std::size_t i = 0; i < cfg.estimators.size(); ++i)
    builtin_registry().create(cfg.estimators[i], SensorRig::paper_default(), cfg.source,
                              "estimators[" + std::to_string(i) + "]");

  std::map<std::string, OpenDataset> open;
  auto ensure_open = [&](const std::string& ds) -> const OpenDataset& {
    if (!open.count(ds)) {
      std::once_flag begun;
      bool simulated = false;
      const std::string dir = resolve_dataset(cfg, ds, cfg.datasets.at(ds), cache, [&](std::size_t, std::size_t total) {
        std::call_once(begun, [&] {
          simulated = true;
          if (progress.begin) progress.begin("simulate " + ds, total);
        });
        if (progress.tick) progress.tick(1);
      });
      if (simulated && progress.end) progress.end();
      result.dataset_dirs[ds] = dir;
      open.emplace(ds, open_dataset(dir, cfg.eval));
    }
    return open.at(ds);
  };
  // Every protocol's split first, then the fits (side by side where parallel_fits allows),
  // then the tests, one protocol after another with every thread.
  std::vector<PlannedProtocol> plan;
  std::set<std::string> tested_cases;  // of options.only_cases
  for (const auto& spec : cfg.protocols) {
    const std::string ds = cfg.fitted_dataset(spec);
    const OpenDataset& d = ensure_open(ds);
    const OpenDataset& t = spec.test_dataset.empty() ? d : ensure_open(spec.test_dataset);
    const data::ObservationOptions obs_options;
    Split split = spec.cross_dataset()
                      ? make_cross_split(spec, d.cases, t.cases, cfg.seed, cfg.fits_on_its_test_dataset(spec))
                      : make_split(spec, d.cases, cfg.seed, obs_options.pressure_window_samples * obs_options.pressure_period_s);
    if (!options.only_cases.empty()) keep_cases(split, t, options.only_cases, tested_cases);
    spdlog::info("protocol {}: {} training observations on {}, {} test observations on {}", spec.result_name(),
                 split.train_count(), ds, split.test_count(), spec.test_dataset.empty() ? ds : spec.test_dataset);
    plan.push_back({&spec, &d, &t, std::move(split)});
  }
  check_cases_tested(cfg, options.only_cases, tested_cases);
  std::vector<Fleet> fleets = build_fleets(cfg, plan, result.threads, progress, result.fits);
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const PlannedProtocol& q = plan[k];
    Fleet& fleet = fleets[k];
    const std::string protocol = q.spec->result_name();
    if (progress.begin) progress.begin("test (" + protocol + ")", q.split.test_count());
    std::vector<Prediction> preds = run_test(fleet, *q.test, q.split, protocol, cfg.eval, progress);
    if (progress.end) progress.end();
    add_results(result, preds, fleet, protocol, cfg);
    const long recalled = fleet.memo->estimates().recalled();
    result.recalled_estimates += recalled;
    if (recalled > 0)
      spdlog::info("protocol {}: {} pipeline member estimates recalled from the listed estimators, not recomputed",
                   protocol, recalled);
    for (auto& p : preds) result.predictions.push_back(std::move(p));
    fleet = Fleet{};  // its estimators are done with
  }
  result.wall_s = seconds_since(t0);
  return result;
}

}  // namespace trifuse::eval
