#include "trifuse/eval/train_run.hpp"

#include <chrono>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "eval/fitting.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/eval/builtin_estimators.hpp"

namespace trifuse::eval {

namespace {

// The learned_net named `wanted`, or the first one.
std::size_t find_learned(const ExperimentConfig& cfg, const std::string& wanted) {
  auto learned = [&](std::size_t i) {
    const YAML::Node& n = cfg.estimators[i];
    return n["type"] && n["type"].as<std::string>() == "learned_net";
  };
  if (!wanted.empty()) {
    const std::size_t i = find_estimator(cfg, wanted);
    const YAML::Node saved = saved_estimator_view(cfg.estimators[i]);
    if (!learned(i) && saved.IsMap() && saved["type"] && saved["type"].as<std::string>() == "learned_net")
      throw ConfigError({cfg.source + ": estimators[" + std::to_string(i) + "] (" + wanted +
                         ") is a saved network (" + cfg.estimators[i]["file"].Scalar() +
                         "): it is trained already; train its source config to train it again"});
    if (!learned(i))
      throw ConfigError({cfg.source + ": estimators[" + std::to_string(i) + "] (" + wanted +
                         ") is not a learned_net; trifuse train trains networks"});
    return i;
  }
  for (std::size_t i = 0; i < cfg.estimators.size(); ++i)
    if (learned(i)) return i;
  throw ConfigError({cfg.source + ": no learned_net estimator (learned ones: none)"});
}

}  // namespace

TrainRunResult run_training(const ExperimentConfig& cfg, const TrainRequest& req, const BenchProgress& progress,
                            const std::function<void(Estimator&)>& prepare) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t index = find_learned(cfg, req.estimator);
  const ProtocolSpec& spec = find_protocol(cfg, req.protocol);
  YAML::Node node = YAML::Clone(cfg.estimators[index]);
  node["checkpoint_dir"] = req.out_dir;
  node["resume"] = req.resume;
  const ProtocolData data = open_protocol(cfg, spec, req.threads);
  const OpenDataset& d = data.fitted;
  const Split& split = data.split;
  const std::string& ds = data.dataset;
  auto estimator = builtin_registry().create(node, d.reader->header().rig, cfg.source,
                                             "estimators[" + std::to_string(index) + "]");
  if (prepare) prepare(*estimator);
  std::error_code dir_error;
  std::filesystem::create_directories(req.out_dir, dir_error);
  if (dir_error) throw DataError(req.out_dir + ": cannot create the output directory (" + dir_error.message() + ")");
  spdlog::info("train {} on the {} training split of {}: {} observations, checkpoints in {}", estimator->name(),
               spec.result_name(), ds, split.train_count(), req.out_dir);
  if (progress.begin) progress.begin("preprocess " + estimator->name(), split.train_count());
  fit_one(*estimator, d, split, progress);
  if (progress.end) progress.end();
  TrainRunResult r{estimator->name(), spec.result_name(), (std::filesystem::path(req.out_dir) / "checkpoint.pt").string(),
                   split.train_count()};
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace trifuse::eval
