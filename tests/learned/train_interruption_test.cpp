// `trifuse train` as a vehicle operator's run meets it: killed with SIGKILL at an arbitrary point
// (twice), it leaves a whole checkpoint of a finished epoch, and --resume ends with the weights an
// uninterrupted run gets, bit for bit. A full disk (a tmpfs of fixed size in a private mount
// namespace) and a directory it may not write (as an unprivileged user) give a clear error
// naming the checkpoint, keep the last good checkpoint, and leave no temporary file.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "data/test_dataset.hpp"
#include "learned/checkpoint.hpp"
#include "learned/network.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/learned/learned_estimator.hpp"

namespace trifuse::learned {
namespace {

using data::testing::read_text;
using data::testing::TempDir;
namespace fs = std::filesystem;

constexpr int kEpochs = 30;

// An experiment on the fixture dataset (one real case), with a recipe whose every random part is
// on: AdamW one-cycle, augmentation, dropout; 32 px keeps an epoch short, while the NETWORK.md
// widths keep a checkpoint large enough (tens of MB) that a kill often lands inside a write.
std::string write_experiment(const TempDir& dir) {
  const std::string path = dir.sub("experiment.yaml");
  std::ofstream out(path);
  out << "name: interruption\nseed: 1\n"
      << "datasets:\n  fixture:\n    dir: " << TRIFUSE_SOURCE_DIR << "/tests/data/fixture\n"
      << "protocols:\n  - type: paper\n    split: random\n    train_fraction: 0.75\n"
      << "estimators:\n  - type: learned_net\n    name: net\n    preprocess_workers: 1\n"
      << "    model_set: [\"input.size_px=32\", \"head.dropout=0.2\"]\n"
      << "    train: {epochs: " << kEpochs << ", batch_size: 2, optimizer: adamw, learning_rate: 0.001,"
      << " schedule: one_cycle, validation: none, seed: 5, threads: 1, loader_workers: 1,"
      << " augment: {brightness: 0.2, image_noise_sd: 0.02, pressure_noise_pa: 2.0}}\n";
  return path;
}

std::string train_command(const std::string& experiment, const std::string& out_dir, bool resume) {
  return std::string("'") + TRIFUSE_CLI_PATH + "' train '" + experiment + "' --estimator net --protocol paper --out '" +
         out_dir + "'" + (resume ? " --resume" : "");
}

int run(const std::string& cmd, const std::string& log) {
  const int status = std::system((cmd + " > '" + log + "' 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The epochs a checkpoint file holds, or -1 while there is none (or it cannot be read: a
// half-written checkpoint would show here as a failure to read a file that exists).
int epochs_done(const std::string& checkpoint) {
  if (!fs::exists(checkpoint)) return -1;
  return read_checkpoint_meta(checkpoint).epochs_done;
}

// Starts `trifuse train`, SIGKILLs it as soon as its checkpoint holds `kill_at` epochs, and
// returns the epochs the checkpoint holds after the kill.
int train_and_kill(const std::string& cmd, const std::string& checkpoint, int kill_at, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + cmd + " > '" + log + "' 2>&1").c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (std::chrono::steady_clock::now() < deadline) {
    int e = -1;
    try {
      e = epochs_done(checkpoint);
    } catch (const Error&) {
      e = -1;  // the rename is atomic, so this never happens; the assertion after the kill says so
    }
    if (e >= kill_at) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  // `exec` made `pid` trifuse itself.
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the run ended before the kill:\n" << read_text(log);
  return epochs_done(checkpoint);
}

// Every parameter and buffer (BatchNorm statistics too) of the network a checkpoint holds.
std::vector<torch::Tensor> weights(const std::string& checkpoint) {
  CheckpointFile file(checkpoint);
  const auto cfg = config::load<NetworkConfig>(config::load_string(file.meta().network_yaml, checkpoint), checkpoint, "");
  TrimodalNet net(cfg);
  file.load_weights(net, nullptr, nullptr);
  std::vector<torch::Tensor> out;
  for (const auto& p : net->named_parameters()) out.push_back(p.value());
  for (const auto& b : net->named_buffers()) out.push_back(b.value());
  return out;
}

std::size_t temporary_files(const std::string& dir) {
  std::size_t n = 0;
  for (const auto& f : fs::directory_iterator(dir)) n += f.path().filename().string().find(".tmp.") != std::string::npos;
  return n;
}

TEST(TrainInterruption, SigkillTwiceThenResumeGivesTheUninterruptedWeights) {
  TempDir dir;
  const std::string experiment = write_experiment(dir);
  ASSERT_EQ(run(train_command(experiment, dir.sub("whole"), false), dir.sub("whole.log")), 0) << read_text(dir.sub("whole.log"));
  const std::string reference = dir.sub("whole/checkpoint.pt");
  ASSERT_EQ(epochs_done(reference), kEpochs);

  const std::string killed = dir.sub("killed/checkpoint.pt");
  const int first = train_and_kill(train_command(experiment, dir.sub("killed"), false), killed, 3, dir.sub("kill1.log"));
  EXPECT_GE(first, 3);
  EXPECT_LT(first, kEpochs);
  const int second = train_and_kill(train_command(experiment, dir.sub("killed"), true), killed, first + 3, dir.sub("kill2.log"));
  EXPECT_GE(second, first + 3);
  EXPECT_LT(second, kEpochs);
  RecordProperty("killed_after_epochs", std::to_string(first) + "," + std::to_string(second));

  ASSERT_EQ(run(train_command(experiment, dir.sub("killed"), true), dir.sub("resume.log")), 0) << read_text(dir.sub("resume.log"));
  ASSERT_EQ(epochs_done(killed), kEpochs);
  EXPECT_EQ(temporary_files(dir.sub("killed")), 0u) << "a kill's partial temporary file is cleaned up";
  const auto a = weights(reference), b = weights(killed);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(torch::equal(a[i], b[i])) << "tensor " << i;
}

// Fills a tmpfs just large enough for one checkpoint: the second epoch's write fails for want of
// space. Needs root (mount namespaces); skipped otherwise.
TEST(TrainInterruption, AFullDiskIsAClearErrorAndKeepsTheLastCheckpoint) {
  if (::geteuid() != 0 || std::system("unshare -m true > /dev/null 2>&1") != 0) GTEST_SKIP() << "needs root for a tmpfs";
  TempDir dir;
  const std::string experiment = write_experiment(dir);
  // The size of a checkpoint in the middle of a run (weights, best weights, optimizer state).
  ASSERT_GE(train_and_kill(train_command(experiment, dir.sub("probe"), false), dir.sub("probe/checkpoint.pt"), 1,
                           dir.sub("probe.log")), 1);
  const auto one = fs::file_size(dir.sub("probe/checkpoint.pt"));
  const std::string disk = dir.sub("disk");
  fs::create_directories(disk);
  // Room for one checkpoint and a third of another (the sample cache goes elsewhere: none here).
  const std::string size_kb = std::to_string((one + one / 3) / 1024);
  const std::string inner = "mount -t tmpfs -o size=" + size_kb + "k tmpfs '" + disk + "' && " +
                            train_command(experiment, disk + "/run", false) +
                            "; code=\\$?; ls '" + disk + "/run' > '" + dir.sub("listing") + "'; cp '" + disk +
                            "/run/checkpoint.pt' '" + dir.sub("kept.pt") + "'; exit \\$code";
  const int code = run("unshare -m --propagation private sh -c \"" + inner + "\"", dir.sub("full.log"));
  const std::string log = read_text(dir.sub("full.log"));
  EXPECT_NE(code, 0) << log;
  EXPECT_NE(log.find(disk + "/run/checkpoint.pt"), std::string::npos) << log << read_text(dir.sub("listing"));
  EXPECT_NE(log.find("No space left on device"), std::string::npos) << log;
  EXPECT_EQ(log.find("unexpected error"), std::string::npos) << log;
  EXPECT_EQ(epochs_done(dir.sub("kept.pt")), 1) << "the last good checkpoint is kept\n" << log;
  EXPECT_EQ(read_text(dir.sub("listing")).find(".tmp."), std::string::npos) << read_text(dir.sub("listing"));
}

// As an unprivileged user (root may write anywhere) in a directory owned by root.
TEST(TrainInterruption, AnUnwritableDirectoryIsAClearError) {
  TempDir dir;
  const std::string experiment = write_experiment(dir);
  const std::string locked = dir.sub("locked");
  fs::create_directories(locked);
  fs::permissions(locked, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(dir.str(), fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
  std::string cmd = train_command(experiment, locked + "/run", false) + " --set estimators[0].train.epochs=1";
  if (::geteuid() == 0) {
    if (std::system("command -v setpriv > /dev/null") != 0) GTEST_SKIP() << "needs setpriv to drop root";
    cmd = "setpriv --reuid=65534 --regid=65534 --clear-groups " + cmd;
  } else {
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  }
  const int code = run(cmd, dir.sub("locked.log"));
  const std::string log = read_text(dir.sub("locked.log"));
  EXPECT_NE(code, 0) << log;
  EXPECT_NE(log.find(locked + "/run"), std::string::npos) << log;
  EXPECT_NE(log.find("Permission denied"), std::string::npos) << log;
  EXPECT_EQ(log.find("unexpected error"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(locked + "/run/checkpoint.pt"));
}

}  // namespace
}  // namespace trifuse::learned
