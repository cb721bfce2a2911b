// Replays checkpoint_fuzzer's seed corpus (fuzz/corpus/checkpoint_fuzzer/) and every input it
// found (tests/learned/fuzz_regressions/checkpoint/) through the fuzz target's own body
// (fuzz/checkpoint_fuzz.hpp) on the normal build: each is loaded or rejected with a trifuse
// error naming the file. The seeds must also be what they claim: real checkpoints of the fuzz
// model that a learned_net loads and answers with, so the fuzzer starts from the real format.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "fuzz/checkpoint_fuzz.hpp"

namespace trifuse::learned {
namespace {

namespace fs = std::filesystem;

const fs::path kSeeds = fs::path(TRIFUSE_SOURCE_DIR) / "fuzz/corpus/checkpoint_fuzzer";
const fs::path kFound = fs::path(TRIFUSE_SOURCE_DIR) / "tests/learned/fuzz_regressions/checkpoint";

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& f : fs::directory_iterator(dir))
    if (f.is_regular_file() && f.path().filename() != "README.md") out.push_back(f.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(CheckpointFuzzRegressions, EverySeedAndFoundInputIsLoadedOrRejectedCleanly) {
  std::size_t n = 0;
  for (const auto& dir : {kSeeds, kFound})
    for (const auto& f : files_in(dir)) {
      ++n;
      EXPECT_NO_THROW(fuzz::checkpoint(fuzz::read_bytes(f.string()))) << f;
    }
  EXPECT_GE(n, 3u);
}

TEST(CheckpointFuzzRegressions, TheSeedsAreRealCheckpointsOfTheFuzzModel) {
  int loaded = 0;
  for (const auto& f : files_in(kSeeds)) {
    if (f.filename().string().rfind("foreign", 0) == 0) {
      EXPECT_THROW((void)checkpoint_summary_json(f.string()), ModelError) << f;
      continue;
    }
    SCOPED_TRACE(f.string());
    EXPECT_NE(checkpoint_summary_json(f.string()).find("trifuse.checkpoint/1"), std::string::npos);
    LearnedEstimatorOptions o;
    o.model = TRIFUSE_FUZZ_CHECKPOINT_MODEL;
    o.checkpoint = f.string();
    if (f.filename().string().rfind("stopped", 0) == 0) {
      // An interrupted run's checkpoint is for --resume, not for estimating.
      EXPECT_THROW(LearnedEstimator("seed", o, SensorRig::paper_default(), "test"), ModelError);
      ++loaded;
      continue;
    }
    LearnedEstimator net("seed", o, SensorRig::paper_default(), "test");
    EXPECT_TRUE(net.trained());
    const Estimate e = net.estimate(fuzz::checkpoint_probe_observation());
    EXPECT_TRUE(e.valid) << e.invalid_reason;
    ++loaded;
  }
  EXPECT_EQ(loaded, 3);  // two finished, one stopped
}

}  // namespace
}  // namespace trifuse::learned
