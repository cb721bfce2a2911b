// check_dataset: a good dataset has no problem; each kind of damage is reported with its file
// and line, and checking goes on after a problem.
#include "trifuse/data/dataset_check.hpp"

#include "data/test_dataset.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse::data {
namespace {

using namespace trifuse::data::testing;

class DatasetCheckTest : public ::testing::Test {
 protected:
  void SetUp() override { write_small_dataset(tmp_.str(), ImageFormat::kJpeg); }
  std::string path(const std::string& rel) const { return tmp_.sub(rel); }
  std::vector<DataProblem> check(const CheckOptions& o = {}) const { return check_dataset(tmp_.str(), o); }
  /// Expects exactly one problem, in `rel` at `line`, whose message contains `words`.
  void expect_one(const std::string& rel, int line, const std::string& words) const {
    const auto ps = check();
    ASSERT_EQ(ps.size(), 1u) << all_text(ps);
    EXPECT_EQ(ps[0].file, path(rel)) << all_text(ps);
    EXPECT_EQ(ps[0].line, line) << all_text(ps);
    EXPECT_NE(ps[0].message.find(words), std::string::npos) << all_text(ps);
  }
  void replace_line(const std::string& rel, std::size_t index, const std::string& text) const {
    auto lines = read_lines(path(rel));
    lines.at(index) = text;
    write_lines(path(rel), lines);
  }
  TempDir tmp_;
};

TEST_F(DatasetCheckTest, GoodDatasetHasNoProblem) {
  const auto ps = check();
  EXPECT_TRUE(ps.empty()) << all_text(ps);
  std::size_t calls = 0, last_total = 0;
  check_dataset(tmp_.str(), {}, [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_EQ(done, calls);
    last_total = total;
  });
  EXPECT_EQ(calls, 3u);
  EXPECT_EQ(last_total, 3u);
}

TEST_F(DatasetCheckTest, MissingDatasetYaml) {
  fs::remove(path("dataset.yaml"));
  expect_one("dataset.yaml", 0, "missing file");
}

TEST_F(DatasetCheckTest, MalformedDatasetYamlNamesLine) {
  auto lines = read_lines(path("dataset.yaml"));
  for (auto& l : lines)
    if (l.rfind("seed:", 0) == 0) l = "seed: lots";
  write_lines(path("dataset.yaml"), lines);
  const auto ps = check();
  ASSERT_EQ(ps.size(), 1u) << all_text(ps);
  EXPECT_EQ(ps[0].file, path("dataset.yaml"));
  EXPECT_GT(ps[0].line, 1);
  EXPECT_NE(ps[0].message.find("seed"), std::string::npos);
}

// A dataset.yaml cut before its `cases` read as a sound dataset of no cases (the loader took
// the defaults of the missing keys).
TEST_F(DatasetCheckTest, TruncatedDatasetYamlIsNotASoundEmptyDataset) {
  auto lines = read_lines(path("dataset.yaml"));
  std::size_t cut = 0;
  while (cut < lines.size() && lines[cut].rfind("rig:", 0) != 0) ++cut;
  ASSERT_LT(cut + 5, lines.size());
  lines.resize(cut + 5);  // a few lines into the rig
  write_lines(path("dataset.yaml"), lines);
  const auto ps = check();
  ASSERT_FALSE(ps.empty());
  EXPECT_EQ(ps[0].file, path("dataset.yaml")) << all_text(ps);
  EXPECT_NE(all_text(ps).find("cases: missing"), std::string::npos) << all_text(ps);
  EXPECT_NE(all_text(ps).find("truncated"), std::string::npos) << all_text(ps);
  EXPECT_THROW(DatasetReader{tmp_.str()}, ConfigError);
}

TEST_F(DatasetCheckTest, MissingCaseDirectory) {
  fs::remove_all(path("cases/c1"));
  expect_one("cases/c1", 0, "missing case directory");
}

TEST_F(DatasetCheckTest, MissingCaseYaml) {
  fs::remove(path("cases/c2/case.yaml"));
  expect_one("cases/c2/case.yaml", 0, "missing file");
}

TEST_F(DatasetCheckTest, MissingCsv) {
  fs::remove(path("cases/c0/acoustic.csv"));
  expect_one("cases/c0/acoustic.csv", 0, "missing file");
}

TEST_F(DatasetCheckTest, MissingImage) {
  fs::remove(path("cases/c0/camera/000001_right.jpg"));
  expect_one("cases/c0/camera/000001_right.jpg", 0, "missing file");
  EXPECT_NE(check()[0].message.find("frames.csv:3"), std::string::npos);
}

TEST_F(DatasetCheckTest, CsvTruncatedMidLine) {
  std::string text = read_text(path("cases/c0/pressure.csv"));
  text.resize(text.size() - 7);
  write_text(path("cases/c0/pressure.csv"), text);
  expect_one("cases/c0/pressure.csv", 31, "no newline");
}

TEST_F(DatasetCheckTest, CsvMissingRowsAgainstCaseYaml) {
  auto lines = read_lines(path("cases/c0/acoustic.csv"));
  lines.resize(lines.size() - 3);
  write_lines(path("cases/c0/acoustic.csv"), lines);
  expect_one("cases/c0/acoustic.csv", 0, "has 57 rows");
}

TEST_F(DatasetCheckTest, CsvWrongFieldCount) {
  replace_line("cases/c1/acoustic.csv", 4, "0.15,3");
  expect_one("cases/c1/acoustic.csv", 5, "expected 3 fields, got 2");
}

TEST_F(DatasetCheckTest, NanTimestamp) {
  replace_line("cases/c0/acoustic.csv", 4, "nan,3,0.53");
  expect_one("cases/c0/acoustic.csv", 5, "t_s is nan");
}

TEST_F(DatasetCheckTest, DecreasingTimestamp) {
  const std::string line = read_lines(path("cases/c0/pressure.csv"))[7];  // row 6 at 0.6 s
  replace_line("cases/c0/pressure.csv", 7, "0.1" + line.substr(line.find(',')));
  expect_one("cases/c0/pressure.csv", 8, "decreases");
}

TEST_F(DatasetCheckTest, DecreasingTimestampInFrames) {
  replace_line("cases/c0/frames.csv", 3, "2,2.1,camera/000002_left.jpg,camera/000002_right.jpg");
  expect_one("cases/c0/frames.csv", 4, "t_s decreases: 2.1 after 2.25 at line 3");
}

TEST_F(DatasetCheckTest, UnparsableNumber) {
  replace_line("cases/c0/acoustic.csv", 10, "0.45,1,1.2.3");
  expect_one("cases/c0/acoustic.csv", 11, "cannot parse '1.2.3'");
}

TEST_F(DatasetCheckTest, ImageThatDoesNotDecode) {
  write_text(path("cases/c2/camera/000000_left.jpg"), "this is not a jpeg at all");
  expect_one("cases/c2/camera/000000_left.jpg", 0, "does not decode");
  CheckOptions no_decode;
  no_decode.decode_images = false;
  EXPECT_TRUE(check(no_decode).empty());
  CheckOptions sampled;
  sampled.image_sample_every = 2;  // frames 0 and 2 of each case are decoded
  EXPECT_EQ(check(sampled).size(), 1u);
}

TEST_F(DatasetCheckTest, CaseYamlMissingKey) {
  auto lines = read_lines(path("cases/c0/case.yaml"));
  std::vector<std::string> kept;
  for (const auto& l : lines)
    if (l.find("direction:") == std::string::npos) kept.push_back(l);
  write_lines(path("cases/c0/case.yaml"), kept);
  const auto ps = check();
  ASSERT_EQ(ps.size(), 1u) << all_text(ps);
  EXPECT_EQ(ps[0].file, path("cases/c0/case.yaml"));
  EXPECT_GT(ps[0].line, 0);
  EXPECT_NE(ps[0].message.find("truth.direction: missing key"), std::string::npos) << all_text(ps);
}

TEST_F(DatasetCheckTest, SensorIndexOutOfRange) {
  replace_line("cases/c0/acoustic.csv", 2, "0.05,7,0.51");
  expect_one("cases/c0/acoustic.csv", 3, "sensor 7 is out of range");
}

TEST_F(DatasetCheckTest, PressureColumnsDoNotMatchRig) {
  auto lines = read_lines(path("cases/c1/pressure.csv"));
  for (auto& l : lines) l = l.substr(0, l.rfind(','));  // drop the last port everywhere
  write_lines(path("cases/c1/pressure.csv"), lines);
  expect_one("cases/c1/pressure.csv", 1, "9 pressure ports");
}

TEST_F(DatasetCheckTest, ListsEveryProblemAndHonoursLimit) {
  fs::remove(path("cases/c0/camera/000000_left.jpg"));
  replace_line("cases/c1/acoustic.csv", 2, "0.05,9,0.51");
  replace_line("cases/c1/acoustic.csv", 6, "x,1,0.51");
  fs::remove(path("cases/c2/pressure.csv"));
  const auto ps = check();
  ASSERT_EQ(ps.size(), 4u) << all_text(ps);
  EXPECT_EQ(ps[0].file, path("cases/c0/camera/000000_left.jpg"));
  EXPECT_EQ(ps[1].to_string(), path("cases/c1/acoustic.csv") + ":3: sensor 9 is out of range: the rig has 4 rangers (0..3)");
  EXPECT_EQ(ps[2].line, 7);
  EXPECT_EQ(ps[3].to_string(), path("cases/c2/pressure.csv") + ": missing file");
  CheckOptions limited;
  limited.max_problems = 2;
  EXPECT_EQ(check(limited).size(), 2u);
  limited.max_problems = -1;
  EXPECT_THROW(check(limited), ConfigError);
}

}  // namespace
}  // namespace trifuse::data
