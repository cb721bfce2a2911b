// trifuse train: trains one learned estimator of an experiment on one protocol's training split,
// with a progress bar per epoch and a checkpoint after each; SIGINT stops after the current batch
// and --resume continues from the last finished epoch.
#include <csignal>
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "trifuse/eval/experiment_config.hpp"
#include "trifuse/eval/train_run.hpp"

#if TRIFUSE_HAS_LEARNED
#include "trifuse/learned/learned_estimator.hpp"
#endif

namespace trifuse::cli {

namespace {

struct TrainArgs {
  std::string config, out, estimator, protocol;
  std::vector<std::string> overrides;
  bool resume = false;
  int threads = 0;
};

#if TRIFUSE_HAS_LEARNED
extern "C" void on_sigint(int) { learned::training_stop_flag().store(true); }

int train(const TrainArgs& a) {
  const eval::ExperimentConfig cfg = eval::ExperimentConfig::load(a.config, a.overrides);
  std::unique_ptr<ProgressBar> bar;  // one at a time: preprocessing, then each epoch
  const eval::BenchProgress data = stage_progress_bars(bar);
  learned::TrainProgress epochs;
  epochs.begin_epoch = [&](int epoch, int total, std::size_t samples) {
    bar.reset();
    bar = std::make_unique<ProgressBar>("epoch " + std::to_string(epoch) + "/" + std::to_string(total), samples);
  };
  epochs.tick = [&](std::size_t n, double, double) { if (bar) bar->tick(n); };
  epochs.end_epoch = [&](const learned::EpochRecord&) { bar.reset(); };  // the trainer logs the epoch
  eval::TrainRequest req{a.estimator, a.protocol, a.out, a.resume, a.threads};
  std::signal(SIGINT, on_sigint);
  try {
    const auto r = eval::run_training(cfg, req, data, [&](Estimator& e) {
      if (auto* l = dynamic_cast<learned::LearnedEstimator*>(&e)) l->set_progress(epochs);
    });
    std::signal(SIGINT, SIG_DFL);
    std::cout << "trained " << r.estimator << " on " << r.train_observations << " observations (" << r.protocol
              << ") in " << fmt::format("{:.1f}", r.seconds) << " s\ncheckpoint: " << r.checkpoint << "\n";
    return kOk;
  } catch (const learned::TrainingStopped& e) {
    std::signal(SIGINT, SIG_DFL);
    bar.reset();
    spdlog::warn("{}; continue with --resume", e.what());
    return 130;
  }
}
#endif

}  // namespace

void add_train_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<TrainArgs>();
  auto* cmd = app.add_subcommand(
      "train",
      "Train a learned estimator of an experiment (configs/experiments/learned.yaml) on one protocol's training\n"
      "split, as trifuse bench would, writing OUT/checkpoint.pt after every epoch. Ctrl-C stops after the\n"
      "current batch; --resume continues. Example:\n"
      "  trifuse train configs/experiments/learned.yaml --estimator trimodal_net --out out/train/trimodal");
  cmd->add_option("config", args->config, "Experiment config (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out,-o", args->out, "Checkpoint directory")->required();
  cmd->add_option("--estimator,-e", args->estimator, "Estimator name (default: the first learned_net)");
  cmd->add_option("--protocol,-p", args->protocol, "Protocol result name, e.g. paper_random (default: the first)");
  cmd->add_flag("--resume", args->resume, "Continue from OUT/checkpoint.pt");
  cmd->add_option("--threads,-j", args->threads, "Threads for simulating a missing dataset (0: every core)");
  add_set_option(*cmd, args->overrides);
  cmd->callback([&exit_code, args]() {
#if TRIFUSE_HAS_LEARNED
    exit_code = train(*args);
#else
    spdlog::error("`trifuse train` needs the learned layer (configure with -DTRIFUSE_WITH_TORCH=ON)");
    exit_code = kNotAvailable;
#endif
  });
}

}  // namespace trifuse::cli
