// Atomic files and directory replacement: nothing already written is lost at any crash point.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "trifuse/core/atomic_file.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse {
namespace {

namespace fs = std::filesystem;

struct Dir {
  fs::path p = fs::temp_directory_path() / ("trifuse_atomic_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
  Dir() { fs::remove_all(p); fs::create_directories(p); }
  ~Dir() { std::error_code ec; fs::remove_all(p, ec); }
};

std::string read(const fs::path& f) {
  std::ifstream in(f);
  std::string s;
  std::getline(in, s);
  return s;
}

void make_dir_with(const fs::path& d, const std::string& text) {
  fs::create_directories(d);
  std::ofstream(d / "data.txt") << text;
}

TEST(AtomicFile, WritesAndReplacesWholeFiles) {
  Dir d;
  write_file_atomically((d.p / "a.txt").string(), "one");
  write_file_atomically((d.p / "a.txt").string(), "two");
  EXPECT_EQ(read(d.p / "a.txt"), "two");
  for (const auto& e : fs::directory_iterator(d.p)) EXPECT_EQ(e.path().filename(), "a.txt");  // no temporaries left
}

TEST(ReplaceDirectory, SwapsInTheNewOneAndLeavesNoOld) {
  Dir d;
  make_dir_with(d.p / "out", "old");
  make_dir_with(d.p / "out.partial", "new");
  replace_directory((d.p / "out.partial").string(), (d.p / "out").string());
  EXPECT_EQ(read(d.p / "out/data.txt"), "new");
  EXPECT_FALSE(fs::exists(d.p / "out.old"));
  EXPECT_FALSE(fs::exists(d.p / "out.partial"));
}

// A crash between the two renames leaves only out.old. The next run must not delete it: it is
// restored before any new work, and a replace that follows still works.
TEST(ReplaceDirectory, ACrashBetweenTheRenamesLosesNothing) {
  Dir d;
  make_dir_with(d.p / "out.old", "old");
  restore_interrupted_replace((d.p / "out").string());
  EXPECT_EQ(read(d.p / "out/data.txt"), "old");
  EXPECT_FALSE(fs::exists(d.p / "out.old"));
  // Same state again, then a replace without an explicit restore first.
  fs::rename(d.p / "out", d.p / "out.old");
  make_dir_with(d.p / "out.partial", "new");
  replace_directory((d.p / "out.partial").string(), (d.p / "out").string());
  EXPECT_EQ(read(d.p / "out/data.txt"), "new");
  // Nothing to restore when the target exists: an unrelated out.old stays untouched.
  make_dir_with(d.p / "out.old", "stale");
  restore_interrupted_replace((d.p / "out").string());
  EXPECT_EQ(read(d.p / "out/data.txt"), "new");
}

// A writer killed mid-write leaves its temporary file; the next writer removes it, but not one
// of a writer that still runs, nor another file's.
TEST(WriteFileAtomically, StaleTemporariesOfDeadWritersAreRemoved) {
  Dir d;
  const std::string target = (d.p / "ck.pt").string();
  const fs::path dead = d.p / "ck.pt.tmp.99999999.0";  // beyond any pid_max: no such process
  const fs::path live = d.p / ("ck.pt.tmp." + std::to_string(::getpid()) + ".7");
  const fs::path other = d.p / "other.pt.tmp.99999999.0";
  for (const auto& f : {dead, live, other}) std::ofstream(f) << "partial";
  remove_stale_temporaries(target);
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
}

// A failed write (here: a directory stands where the file goes) names the target, leaves no
// temporary file, and an earlier file beside it is untouched.
TEST(WriteFileAtomically, AFailedWriteNamesTheFileAndKeepsThePreviousOne) {
  Dir d;
  const std::string target = (d.p / "metrics.json").string();
  write_file_atomically(target, "old");
  fs::create_directories(d.p / "blocked.json");  // a directory where the file should go
  try {
    write_file_atomically((d.p / "blocked.json").string(), "new");
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("blocked.json"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(d.p / "metrics.json"), "old");
  for (const auto& f : fs::directory_iterator(d.p))
    EXPECT_EQ(f.path().filename().string().find(".tmp."), std::string::npos) << f.path();
}

}  // namespace
}  // namespace trifuse
