// case.yaml through its one schema (src/data/case_yaml.hpp, config:: fields): each kind of bad
// key is reported with the file, the line and the key path, and a written case.yaml reads back.
#include "trifuse/data/dataset_check.hpp"

#include "data/test_dataset.hpp"
#include "trifuse/data/dataset_reader.hpp"

namespace trifuse::data {
namespace {

using namespace trifuse::data::testing;

class CaseYamlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    write_small_dataset(tmp_.str(), ImageFormat::kPng);
    lines_ = read_lines(yaml());
  }
  std::string yaml() const { return tmp_.sub("cases/c0/case.yaml"); }
  /// 1-based line of the first line of case.yaml that starts with `prefix`.
  int line_of(const std::string& prefix) const {
    for (std::size_t i = 0; i < lines_.size(); ++i)
      if (lines_[i].rfind(prefix, 0) == 0) return static_cast<int>(i) + 1;
    ADD_FAILURE() << "no line starts with '" << prefix << "'";
    return 0;
  }
  void set_line(int line, const std::string& text) {
    lines_.at(static_cast<std::size_t>(line - 1)) = text;
    write_lines(yaml(), lines_);
  }
  void insert_after(int line, const std::string& text) {
    lines_.insert(lines_.begin() + line, text);
    write_lines(yaml(), lines_);
  }
  void erase_line(int line) {
    lines_.erase(lines_.begin() + (line - 1));
    write_lines(yaml(), lines_);
  }
  /// Expects exactly one problem, in case.yaml at `line`, whose message contains `words`.
  void expect_one(int line, const std::string& words) const {
    const auto ps = check_dataset(tmp_.str());
    ASSERT_EQ(ps.size(), 1u) << all_text(ps);
    EXPECT_EQ(ps[0].file, yaml()) << all_text(ps);
    EXPECT_EQ(ps[0].line, line) << all_text(ps);
    EXPECT_NE(ps[0].message.find(words), std::string::npos) << all_text(ps);
  }
  TempDir tmp_;
  std::vector<std::string> lines_;
};

TEST_F(CaseYamlTest, WrittenCaseYamlReadsBack) {
  const auto ps = check_dataset(tmp_.str());
  EXPECT_TRUE(ps.empty()) << all_text(ps);
  const CaseReader c = DatasetReader(tmp_.str()).open_case("c0");
  EXPECT_EQ(c.header().id, "c0");
  EXPECT_EQ(c.frame_count(), 3u);
}

TEST_F(CaseYamlTest, UnknownTopLevelKeyNamesItsLine) {
  const int at = line_of("camera:");
  insert_after(at - 1, "colour: blue");
  expect_one(at, "colour: unknown key");
}

TEST_F(CaseYamlTest, UnknownNestedKeyNamesItsPath) {
  const int at = line_of("  y_m:");
  insert_after(at, "  z_m: 0.25");
  expect_one(at + 1, "truth.z_m: unknown key");
}

TEST_F(CaseYamlTest, WrongTypeNamesTheKeyAndWhatItGot) {
  const int at = line_of("  x_m:");
  set_line(at, "  x_m: far");
  expect_one(at, "truth.x_m: expected a number, got 'far'");
}

TEST_F(CaseYamlTest, NegativeCountIsAWrongType) {
  const int at = line_of("  rows:");  // acoustic.rows, the first rows key
  ASSERT_EQ(lines_.at(static_cast<std::size_t>(at - 2)), "  file: acoustic.csv");
  set_line(at, "  rows: -3");
  expect_one(at, "acoustic.rows: expected a non-negative integer, got '-3'");
}

TEST_F(CaseYamlTest, NullCountIsNotACount) {
  const int at = line_of("  frames:");
  set_line(at, "  frames: ~");
  expect_one(at, "camera.frames: expected a value, got null");
}

TEST_F(CaseYamlTest, WrongDirectionListsTheCodes) {
  const int at = line_of("  direction:");
  set_line(at, "  direction: X");
  expect_one(at, "truth.direction: expected one of {L, S, R}, got 'X'");
}

TEST_F(CaseYamlTest, SectionOfTheWrongShape) {
  const int at = line_of("camera:");
  // camera: [a, b] replaces the mapping and its two keys.
  set_line(at, "camera: [frames.csv, 3]");
  erase_line(at + 1);
  erase_line(at + 1);
  expect_one(at, "camera: expected a mapping, got a sequence");
}

// A missing key is located at the mapping that lacks it (the line of its first key).
TEST_F(CaseYamlTest, MissingKeyNamesItsPathAndTheMappingsLine) {
  const int cam = line_of("camera:");
  ASSERT_EQ(line_of("  index:"), cam + 1);
  erase_line(line_of("  frames:"));
  expect_one(cam + 1, "camera.frames: missing key");
}

TEST_F(CaseYamlTest, MissingTopLevelKeyNamesIt) {
  erase_line(line_of("id:"));
  const auto ps = check_dataset(tmp_.str());
  ASSERT_EQ(ps.size(), 1u) << all_text(ps);
  EXPECT_EQ(ps[0].file, yaml());
  EXPECT_GT(ps[0].line, 0) << all_text(ps);
  EXPECT_NE(ps[0].message.find("id: missing key"), std::string::npos) << all_text(ps);
}

TEST_F(CaseYamlTest, MissingSectionIsOneProblem) {
  // Without `acoustic:` and its keys: one problem, and acoustic.csv is still checked (and fine).
  const int at = line_of("acoustic:");
  erase_line(at);
  erase_line(at);
  erase_line(at);
  const auto ps = check_dataset(tmp_.str());
  ASSERT_EQ(ps.size(), 1u) << all_text(ps);
  EXPECT_EQ(ps[0].file, yaml());
  EXPECT_GT(ps[0].line, 0);
  EXPECT_NE(ps[0].message.find("acoustic: missing key"), std::string::npos) << all_text(ps);
}

TEST_F(CaseYamlTest, FileNameOutsideTheCaseDirectory) {
  const int at = line_of("  file: pressure.csv");
  set_line(at, "  file: ../c1/pressure.csv");
  expect_one(at, "pressure.file: expected a file name in the case directory, got '../c1/pressure.csv'");
}

TEST_F(CaseYamlTest, IdThatIsNotTheDirectorys) {
  const int at = line_of("id:");
  set_line(at, "id: c9");
  expect_one(at, "id: 'c9' does not match the case directory 'c0'");
}

TEST_F(CaseYamlTest, NonFiniteTruth) {
  const int at = line_of("  heading_rad:");
  set_line(at, "  heading_rad: .nan");
  expect_one(at, "truth.heading_rad: must be a finite number");
}

TEST_F(CaseYamlTest, EveryProblemAtOnce) {
  set_line(line_of("  x_m:"), "  x_m: far");
  set_line(line_of("  direction:"), "  direction: X");
  insert_after(line_of("camera:"), "  fps: 4");
  const auto ps = check_dataset(tmp_.str());
  ASSERT_EQ(ps.size(), 3u) << all_text(ps);
  for (const auto& p : ps) {
    EXPECT_EQ(p.file, yaml());
    EXPECT_GT(p.line, 0);
  }
}

}  // namespace
}  // namespace trifuse::data
