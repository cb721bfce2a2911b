// Tests of the options machinery: defaults, unknown keys and wrong types rejected with their
// key path and line, every problem listed at once, dotted overrides.
#include <array>
#include <optional>

#include <gtest/gtest.h>

#include "trifuse/core/config.hpp"

namespace trifuse {
namespace {

enum class Mode { kFast, kSlow };

struct Inner {
  double gain = 1.0;
  std::vector<int> taps = {1, 2};
  template <class V>
  void fields(V& v) {
    v("gain", gain);
    v("taps", taps);
  }
  std::vector<Problem> validate() const {
    Problems p;
    p.require(gain > 0, "gain", "must be > 0");
    return p.take();
  }
};

struct Outer {
  int count = 3;
  std::string label = "x";
  Mode mode = Mode::kFast;
  Eigen::Vector3d offset_m = Eigen::Vector3d(1, 2, 3);
  std::optional<double> limit;
  Inner inner;
  std::vector<Inner> stages;
  template <class V>
  void fields(V& v) {
    v("count", count);
    v("label", label);
    v("mode", mode);
    v("offset_m", offset_m);
    v("limit", limit);
    v("inner", inner);
    v("stages", stages);
  }
  std::vector<Problem> validate() const {
    Problems p;
    p.require(count >= 0, "count", "must be >= 0");
    p.nested("inner", inner.validate());
    for (std::size_t i = 0; i < stages.size(); ++i) p.nested("stages[" + std::to_string(i) + "]", stages[i].validate());
    return p.take();
  }
};

std::vector<std::string> problems_of(const std::string& yaml) {
  try {
    config::load<Outer>(config::load_string(yaml, "test.yaml"), "test.yaml");
  } catch (const ConfigError& e) {
    return e.problems();
  }
  return {};
}

bool any_contains(const std::vector<std::string>& v, const std::string& needle) {
  for (const auto& s : v)
    if (s.find(needle) != std::string::npos) return true;
  return false;
}

}  // namespace
}  // namespace trifuse

namespace trifuse::config {
template <>
struct EnumNames<trifuse::Mode> {
  static std::vector<std::pair<trifuse::Mode, const char*>> items() {
    return {{trifuse::Mode::kFast, "fast"}, {trifuse::Mode::kSlow, "slow"}};
  }
};
}  // namespace trifuse::config

namespace trifuse {
namespace {

TEST(Config, AbsentKeysKeepDefaults) {
  const Outer o = config::load<Outer>(config::load_string("count: 7\n", "t.yaml"), "t.yaml");
  EXPECT_EQ(o.count, 7);
  EXPECT_EQ(o.label, "x");
  EXPECT_EQ(o.inner.taps, (std::vector<int>{1, 2}));
  EXPECT_FALSE(o.limit.has_value());
}

TEST(Config, ReadsEveryFieldType) {
  const Outer o = config::load<Outer>(
      config::load_string("count: 2\nlabel: hello\nmode: slow\noffset_m: [0.5, -1, 2e-3]\nlimit: 4.5\n"
                          "inner: {gain: 2.5, taps: [3]}\nstages: [{gain: 1}, {gain: 3, taps: []}]\n",
                          "t.yaml"),
      "t.yaml");
  EXPECT_EQ(o.mode, Mode::kSlow);
  EXPECT_DOUBLE_EQ(o.offset_m.z(), 2e-3);
  ASSERT_TRUE(o.limit.has_value());
  EXPECT_DOUBLE_EQ(*o.limit, 4.5);
  ASSERT_EQ(o.stages.size(), 2u);
  EXPECT_DOUBLE_EQ(o.stages[1].gain, 3.0);
  EXPECT_TRUE(o.stages[1].taps.empty());
}

TEST(Config, UnknownKeyIsRejectedWithItsPathAndLine) {
  const auto p = problems_of("count: 1\ninner:\n  gain: 2\n  gian: 3\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("test.yaml:4:"), std::string::npos) << p[0];
  EXPECT_NE(p[0].find("inner.gian"), std::string::npos) << p[0];
  EXPECT_NE(p[0].find("unknown key"), std::string::npos) << p[0];
}

// Found by the rig fuzzer: a complex key ("? ...") escaped as YAML::TypedBadConversion.
TEST(Config, AComplexKeyIsRejectedWithItsLine) {
  const auto p = problems_of("count: 1\ninner:\n  ? [gain, 2]\n  : 3\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("test.yaml:3:"), std::string::npos) << p[0];
  EXPECT_NE(p[0].find("inner: a key must be a plain name"), std::string::npos) << p[0];
}

TEST(Config, UnknownKeyInsideASequenceNamesTheIndex) {
  const auto p = problems_of("stages:\n  - {gain: 1}\n  - {gain: 2, bogus: 1}\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("stages[1].bogus"), std::string::npos) << p[0];
}

TEST(Config, WrongTypeIsRejectedWithItsPath) {
  const auto p = problems_of("count: three\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("test.yaml:1:"), std::string::npos) << p[0];
  EXPECT_NE(p[0].find("count: expected an integer, got 'three'"), std::string::npos) << p[0];
  EXPECT_TRUE(any_contains(problems_of("offset_m: [1, 2]\n"), "offset_m: expected a sequence of 3 numbers"));
  EXPECT_TRUE(any_contains(problems_of("inner: 5\n"), "inner: expected a mapping"));
  EXPECT_TRUE(any_contains(problems_of("mode: medium\n"), "mode: expected one of {fast, slow}, got 'medium'"));
  EXPECT_TRUE(any_contains(problems_of("count: 1.5\n"), "count: expected an integer"));
}

// A data file's schema: keys the file must give (config::Required) are reported when absent,
// at the line of the mapping that lacks them, with their key path; the writer writes them all.
struct Record {
  std::string id;
  double x_m = 0;
  std::optional<std::uint64_t> rows;
  Inner inner;
  template <class V>
  void fields(V& v) {
    v("id", id, config::Required{"record id"});
    v("x_m", x_m, config::Required{"position [m]"});
    v("rows", rows, config::Required{"row count"});
    v("inner", inner, config::Required{"nested section"});
  }
};

std::vector<std::string> record_problems(const std::string& yaml, Record& r) {
  std::vector<std::string> problems;
  config::read_into(r, config::load_string(yaml, "rec.yaml"), "rec.yaml", "", problems);
  return problems;
}

TEST(Config, RequiredKeysAreReportedMissingWithPathAndLine) {
  Record r;
  EXPECT_TRUE(record_problems("id: a\nx_m: 1.5\nrows: 3\ninner: {gain: 2}\n", r).empty());
  EXPECT_EQ(r.id, "a");
  EXPECT_EQ(r.rows, std::optional<std::uint64_t>(3));
  EXPECT_DOUBLE_EQ(r.inner.gain, 2.0);
  Record s;
  const auto p = record_problems("id: a\ninner:\n  taps: [1]\n", s);
  ASSERT_EQ(p.size(), 2u) << ::testing::PrintToString(p);
  EXPECT_NE(p[0].find("rec.yaml:1:1: x_m: missing key"), std::string::npos) << p[0];
  EXPECT_NE(p[1].find("rec.yaml:1:1: rows: missing key"), std::string::npos) << p[1];
  EXPECT_FALSE(s.rows.has_value());
  // Inner's own keys are not required: absent, they keep their defaults.
  EXPECT_DOUBLE_EQ(s.inner.gain, 1.0);
  // Null is not a value for a number, nor for a required optional; wrong types as usual.
  Record t;
  const auto q = record_problems("id: a\nx_m: ~\nrows: ~\ninner: 4\n", t);
  ASSERT_EQ(q.size(), 3u) << ::testing::PrintToString(q);
  EXPECT_NE(q[0].find("rec.yaml:2:6: x_m: expected a number, got null"), std::string::npos) << q[0];
  EXPECT_NE(q[1].find("rec.yaml:3:7: rows: expected a value, got null"), std::string::npos) << q[1];
  EXPECT_NE(q[2].find("rec.yaml:4:8: inner: expected a mapping"), std::string::npos) << q[2];
  // Writing gives every key, the required ones included.
  const YAML::Node w = config::to_yaml(r);
  EXPECT_EQ(w["id"].as<std::string>(), "a");
  EXPECT_EQ(w["rows"].as<int>(), 3);
  EXPECT_TRUE(w["inner"].IsMap());
}

TEST(Config, EveryProblemIsListedAtOnce) {
  // Two parse problems in one pass ...
  const auto parse = problems_of("count: x\nlabel: [1]\nextra: 1\ninner: {gain: y}\n");
  EXPECT_EQ(parse.size(), 4u);
  // ... and every validation problem, each located.
  const auto invalid = problems_of("count: -1\ninner: {gain: -2}\nstages: [{gain: 0}]\n");
  ASSERT_EQ(invalid.size(), 3u);
  EXPECT_TRUE(any_contains(invalid, "test.yaml:1:8: count: must be >= 0"));
  EXPECT_TRUE(any_contains(invalid, "inner.gain: must be > 0"));
  EXPECT_TRUE(any_contains(invalid, "stages[0].gain: must be > 0"));
}

TEST(Config, OverridesApplyBeforeValidation) {
  YAML::Node root = config::load_string("count: 1\ninner: {gain: 2}\nstages: [{gain: 1}, {gain: 2}]\n", "t.yaml");
  config::apply_overrides(root, {"count=5", "inner.gain=0.25", "stages[1].gain=9", "stages.0.taps=[7, 8]",
                                 "label=from cli", "offset_m=[0, 0, 1]", "mode=slow"});
  const Outer o = config::load<Outer>(root, "t.yaml");
  EXPECT_EQ(o.count, 5);
  EXPECT_DOUBLE_EQ(o.inner.gain, 0.25);
  EXPECT_DOUBLE_EQ(o.stages[1].gain, 9.0);
  EXPECT_EQ(o.stages[0].taps, (std::vector<int>{7, 8}));
  EXPECT_EQ(o.label, "from cli");
  EXPECT_EQ(o.mode, Mode::kSlow);
  EXPECT_DOUBLE_EQ(o.offset_m.z(), 1.0);

  // An override that creates a key the struct does not know is caught by the reader.
  YAML::Node bad = config::load_string("count: 1\n", "t.yaml");
  config::apply_override(bad, "inner.gian=3");
  try {
    config::load<Outer>(bad, "t.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(any_contains(e.problems(), "inner.gian: unknown key"));
  }
  // An override whose value is invalid is caught by validate().
  YAML::Node neg = config::load_string("count: 1\n", "t.yaml");
  config::apply_override(neg, "count=-4");
  EXPECT_THROW(config::load<Outer>(neg, "t.yaml"), ConfigError);
}

TEST(Config, MalformedOverridesAreRejected) {
  YAML::Node root = config::load_string("count: 1\nstages: [{gain: 1}]\n", "t.yaml");
  EXPECT_THROW(config::apply_override(root, "count"), ConfigError);
  EXPECT_THROW(config::apply_override(root, "=3"), ConfigError);
  EXPECT_THROW(config::apply_override(root, "count.sub=3"), ConfigError);     // walks through a scalar
  EXPECT_THROW(config::apply_override(root, "stages[4].gain=3"), ConfigError);  // out of range
  EXPECT_THROW(config::apply_override(root, "stages.x.gain=3"), ConfigError);   // not an index
  // An index beyond size_t is out of range like any other (it threw std::out_of_range).
  EXPECT_THROW(config::apply_override(root, "stages[99999999999999999999].gain=3"), ConfigError);
  EXPECT_THROW(config::apply_override(root, "stages.99999999999999999999=3"), ConfigError);
  EXPECT_FALSE(config::find(root, "stages[99999999999999999999].gain").IsDefined());
  try {
    config::apply_overrides(root, {"a", "b"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.problems().size(), 2u);
  }
}

TEST(Config, OverridesApplyOnTopOfResolvedDefaults) {
  // The file never lists `stages`; the defaults do, and an override can reach into them.
  Outer defaults;
  defaults.stages = {Inner{}, Inner{}};
  Outer o = defaults;
  config::load_with_overrides(o, config::load_string("count: 2\n", "f.yaml"), "f.yaml",
                              {"stages[1].gain=4", "inner.taps=[9]"});
  EXPECT_EQ(o.count, 2);
  EXPECT_DOUBLE_EQ(o.stages[1].gain, 4.0);
  EXPECT_EQ(o.inner.taps, std::vector<int>{9});

  // Problems from the file and from the overrides come together, each named by its origin.
  Outer bad = defaults;
  try {
    config::load_with_overrides(bad, config::load_string("count: -1\ninner: {gian: 1}\n", "f.yaml"), "f.yaml",
                                {"stages[0].gain=-3", "label.x=1"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(any_contains(e.problems(), "--set label.x=1")) << e.what();  // malformed: walks through a scalar
  }
  try {
    config::load_with_overrides(bad, config::load_string("count: -1\ninner: {gian: 1}\n", "f.yaml"), "f.yaml",
                                {"stages[0].gain=-3", "stages[1].bogus=1"});
    FAIL();
  } catch (const ConfigError& e) {
    const auto& p = e.problems();
    EXPECT_EQ(p.size(), 4u) << e.what();
    EXPECT_TRUE(any_contains(p, "f.yaml:2:9: inner.gian: unknown key (did you mean 'gain'?)")) << e.what();
    EXPECT_TRUE(any_contains(p, "--set: stages[1].bogus: unknown key")) << e.what();
    EXPECT_TRUE(any_contains(p, "f.yaml:1:8: count: must be >= 0")) << e.what();
    EXPECT_TRUE(any_contains(p, "--set stages[0].gain=-3: stages[0].gain: must be > 0")) << e.what();
  }
}

TEST(Config, WriteThenReadIsTheIdentity) {
  Outer o;
  o.count = 11;
  o.label = "round: trip";
  o.mode = Mode::kSlow;
  o.offset_m = Eigen::Vector3d(0.1, 1.0 / 3.0, -7.25);
  o.limit = 0.3;
  o.stages = {Inner{0.7, {4}}, Inner{}};
  const std::string text = config::dump(config::to_yaml(o));
  const Outer back = config::load<Outer>(config::load_string(text, "dump"), "dump");
  EXPECT_EQ(back.count, o.count);
  EXPECT_EQ(back.label, o.label);
  EXPECT_EQ(back.mode, o.mode);
  EXPECT_EQ(back.offset_m, o.offset_m);  // shortest round-trip formatting is exact
  EXPECT_EQ(back.limit, o.limit);
  EXPECT_EQ(back.stages[0].taps, o.stages[0].taps);
  EXPECT_EQ(config::dump(config::to_yaml(back)), text);
}

// Fixed-size matrices (rows) and arrays of non-scalars, as a saved calibration holds them.
struct Shapes {
  std::array<Eigen::Vector2d, 2> points{Eigen::Vector2d(0.5, -1.0), Eigen::Vector2d(0.1, 0.2)};
  Eigen::Matrix2d m = Eigen::Matrix2d::Identity();
  std::array<Eigen::Matrix<double, 2, 3>, 1> blocks{Eigen::Matrix<double, 2, 3>::Zero()};
  template <class V>
  void fields(V& v) {
    v("points", points);
    v("m", m);
    v("blocks", blocks);
  }
};

TEST(Config, MatricesAndArraysOfVectorsRoundTripAndABadShapeIsNamed) {
  Shapes s;
  s.points[1] = Eigen::Vector2d(1.0 / 3.0, 2e-17);
  s.m << 1.0, 0.25, 0.25, 2.0 / 3.0;
  s.blocks[0] << 1, 2, 3, 4, 5, 6;
  const std::string text = config::dump(config::to_yaml(s));
  const Shapes back = config::load<Shapes>(config::load_string(text, "dump"), "dump");
  EXPECT_EQ(back.points[1], s.points[1]);
  EXPECT_EQ(back.m, s.m);
  EXPECT_EQ(back.blocks[0], s.blocks[0]);
  try {
    config::load<Shapes>(config::load_string("m: [[1, 0]]\nblocks: [[[1, 2, 3], [4, 5]]]\npoints: [[1, 2]]\n", "f.yaml"),
                         "f.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("m: expected 2 rows of 2 numbers"), std::string::npos) << w;
    EXPECT_NE(w.find("blocks[0][1]: expected a sequence of 3 numbers"), std::string::npos) << w;
    EXPECT_NE(w.find("points: expected a sequence of 2 items"), std::string::npos) << w;
  }
}

TEST(Config, SyntaxErrorNamesFileAndLine) {
  try {
    config::load_string("a: 1\nb: [1, 2\n", "broken.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.yaml:"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace trifuse
