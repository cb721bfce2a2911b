// Replays every input the fuzzers found (tests/data/fuzz_regressions/<target>/*, see
// scripts/fuzz.sh) and every seed of fuzz/corpus/ through the fuzz targets' own bodies
// (fuzz/fuzz_targets.hpp) on the normal build: each must be read cleanly or rejected with a
// trifuse error naming its file.
#include <gtest/gtest.h>

#include "data/test_dataset.hpp"
#include "fuzz/fuzz_targets.hpp"

namespace trifuse::data {
namespace {

namespace fs = std::filesystem;

const fs::path kRegressions = fs::path(TRIFUSE_SOURCE_DIR) / "tests/data/fuzz_regressions";
const fs::path kCorpus = fs::path(TRIFUSE_SOURCE_DIR) / "fuzz/corpus";

std::size_t replay(const fs::path& dir, const std::function<void(const std::string&)>& target) {
  std::size_t n = 0;
  if (!fs::is_directory(dir)) return n;
  for (const auto& f : fs::directory_iterator(dir)) {
    if (!f.is_regular_file() || f.path().filename() == "README.md") continue;
    ++n;
    EXPECT_NO_THROW(target(fuzz::read_bytes(f.path().string()))) << f.path();
  }
  return n;
}

TEST(FuzzRegressions, EveryFoundInputIsReadOrRejectedCleanly) {
  std::size_t n = 0;
  for (const auto& [name, target] : fuzz::targets()) n += replay(kRegressions / name, target);
  RecordProperty("inputs", static_cast<int>(n));
  for (const auto& d : fs::directory_iterator(kRegressions))
    if (d.is_directory()) EXPECT_TRUE(fuzz::targets().count(d.path().filename().string())) << d.path() << " names no target";
}

TEST(FuzzRegressions, EverySeedIsReadOrRejectedCleanly) {
  for (const auto& [name, target] : fuzz::targets()) EXPECT_GT(replay(kCorpus / (name + "_fuzzer"), target), 0u) << name;
}

}  // namespace
}  // namespace trifuse::data
