// `trifuse dataset check` and `trifuse dataset info` as a user runs them: exit codes and output.
#include <sys/wait.h>

#include <cstdlib>

#include "data/test_dataset.hpp"

namespace trifuse::data {
namespace {

using namespace trifuse::data::testing;

struct CliResult {
  int exit_code = -1;
  std::string out;  ///< stdout: the command's results (problem lines)
  std::string err;  ///< stderr: the log (summary, progress)
};

CliResult run_cli(const TempDir& tmp, const std::string& args) {
  const std::string out = tmp.sub("cli_stdout.txt");
  const std::string cmd = std::string("'") + TRIFUSE_CLI_PATH + "' " + args + " > '" + out + "' 2> '" +
                          tmp.sub("cli_stderr.txt") + "'";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(tmp.sub("cli_stderr.txt"));
  return r;
}

class DatasetCheckCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(TRIFUSE_CLI_PATH)) << "the trifuse binary is not built: " << TRIFUSE_CLI_PATH;
    write_small_dataset(ds(), ImageFormat::kJpeg);
  }
  std::string ds() const { return tmp_.sub("ds"); }
  TempDir tmp_;
};

TEST_F(DatasetCheckCli, GoodDatasetExitsZero) {
  const auto r = run_cli(tmp_, "dataset check '" + ds() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.err.find("sound (3 cases checked)"), std::string::npos) << r.err;  // the log's summary
  EXPECT_TRUE(r.out.empty()) << r.out;                                            // no problem line
  const auto info = run_cli(tmp_, "dataset info '" + ds() + "'");
  EXPECT_EQ(info.exit_code, 0);
  EXPECT_NE(info.out.find("trifuse.dataset/1"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("c1"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("moving: 3 truth rows"), std::string::npos) << info.out;
}

TEST_F(DatasetCheckCli, MissingImageExitsOneAndNamesIt) {
  fs::remove(ds() + "/cases/c1/camera/000000_right.jpg");
  const auto r = run_cli(tmp_, "dataset check '" + ds() + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find(ds() + "/cases/c1/camera/000000_right.jpg: missing file"), std::string::npos) << r.out;
}

TEST_F(DatasetCheckCli, BadTimestampAndCorruptImageAreBothListed) {
  auto lines = read_lines(ds() + "/cases/c0/acoustic.csv");
  lines[4] = "nan,3,0.53";
  write_lines(ds() + "/cases/c0/acoustic.csv", lines);
  write_text(ds() + "/cases/c2/camera/000001_left.jpg", "garbage");
  const auto r = run_cli(tmp_, "dataset check '" + ds() + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find(ds() + "/cases/c0/acoustic.csv:5: t_s is nan"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(ds() + "/cases/c2/camera/000001_left.jpg: image does not decode"), std::string::npos) << r.out;
  // --no-images skips decoding; --max-problems caps the list.
  const auto no_images = run_cli(tmp_, "dataset check --no-images '" + ds() + "'");
  EXPECT_EQ(no_images.exit_code, 1);
  EXPECT_EQ(no_images.out.find("does not decode"), std::string::npos) << no_images.out;
  const auto capped = run_cli(tmp_, "dataset check --max-problems 1 '" + ds() + "'");
  EXPECT_EQ(capped.exit_code, 1);
  std::size_t problem_lines = 0;
  for (std::size_t at = capped.out.find(ds() + "/"); at != std::string::npos; at = capped.out.find(ds() + "/", at + 1))
    if (at == 0 || capped.out[at - 1] == '\n') ++problem_lines;
  EXPECT_EQ(problem_lines, 1u) << capped.out;
}

TEST_F(DatasetCheckCli, TruncatedCsvDecreasingTimeAndMissingKeyAreEachNamed) {
  // pressure.csv cut in the middle of a line.
  const std::string pressure = read_text(ds() + "/cases/c0/pressure.csv");
  write_text(ds() + "/cases/c0/pressure.csv", pressure.substr(0, pressure.size() / 2));
  // frames.csv with a timestamp that goes back.
  auto frames = read_lines(ds() + "/cases/c1/frames.csv");
  ASSERT_GE(frames.size(), 3u);
  std::swap(frames[1], frames[2]);
  write_lines(ds() + "/cases/c1/frames.csv", frames);
  // case.yaml without its truth's direction.
  auto yaml = read_lines(ds() + "/cases/c2/case.yaml");
  std::vector<std::string> kept;
  for (const auto& l : yaml)
    if (l.find("direction:") == std::string::npos) kept.push_back(l);
  ASSERT_LT(kept.size(), yaml.size());
  write_lines(ds() + "/cases/c2/case.yaml", kept);

  const auto r = run_cli(tmp_, "dataset check '" + ds() + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find(ds() + "/cases/c0/pressure.csv:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("truncated"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(ds() + "/cases/c1/frames.csv:3:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(ds() + "/cases/c2/case.yaml"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("direction"), std::string::npos) << r.out;
}

TEST_F(DatasetCheckCli, MissingDatasetYamlExitsOne) {
  fs::remove(ds() + "/dataset.yaml");
  const auto r = run_cli(tmp_, "dataset check '" + ds() + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find(ds() + "/dataset.yaml: missing file"), std::string::npos) << r.out;
  EXPECT_EQ(run_cli(tmp_, "dataset info '" + ds() + "'").exit_code, 1);
}

}  // namespace
}  // namespace trifuse::data
