// The Estimator base class's contract and the registry.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "trifuse/core/config.hpp"
#include "trifuse/core/estimator_registry.hpp"

namespace trifuse {
namespace {

// A small real estimator for the contract: the centroid of the rangers' echo points.
struct RangeCentroidOptions {
  double scale = 1.0;
  template <class V>
  void fields(V& v) {
    v("scale", scale);
  }
  std::vector<Problem> validate() const {
    Problems p;
    p.require(scale > 0, "scale", "must be > 0");
    return p.take();
  }
};

class RangeCentroid : public Estimator {
 public:
  RangeCentroid(std::string name, RangeCentroidOptions o, const SensorRig& rig) : name_(std::move(name)), o_(o), rig_(rig) {}
  std::string name() const override { return name_; }
  Modalities required() const override { return Modality::kAcoustic; }

 protected:
  Estimate estimate_impl(const Observation& obs) override {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int n = 0;
    const Eigen::Isometry3d T = rig_.T_world_head_iso();
    for (int i = 0; i < obs.ranges->range_m.size(); ++i) {
      const double r = obs.ranges->range_m[i];
      if (!std::isfinite(r)) continue;
      const auto& g = rig_.rangers[static_cast<std::size_t>(i)];
      const Eigen::Vector3d p = T * (g.position_head_m + o_.scale * r * g.axis_head());
      sum += p.head<2>();
      ++n;
    }
    if (n == 0) return Estimate::invalid("no ranger heard an echo");
    Estimate e;
    e.valid = true;
    e.position_world_m = sum / n;
    return e;
  }

 private:
  std::string name_;
  RangeCentroidOptions o_;
  const SensorRig& rig_;
};

class Throwing : public Estimator {
 public:
  std::string name() const override { return "throwing"; }
  Modalities required() const override { return Modalities(); }

 protected:
  Estimate estimate_impl(const Observation&) override { throw std::runtime_error("boom"); }
};

EstimatorRegistry make_registry() {
  EstimatorRegistry reg;
  reg.add("range_centroid", "centroid of echo points", [](const EstimatorSpec& s) {
    auto o = config::load<RangeCentroidOptions>(s.options, s.source, s.path);
    return std::make_unique<RangeCentroid>(s.name, o, *s.rig);
  });
  return reg;
}

Observation with_ranges(std::initializer_list<double> r) {
  Observation obs;
  obs.ranges = RangeReadings{};
  obs.ranges->range_m = Eigen::VectorXd(static_cast<Eigen::Index>(r.size()));
  int i = 0;
  for (double v : r) obs.ranges->range_m[i++] = v;
  obs.ranges->age_s = Eigen::VectorXd::Zero(obs.ranges->range_m.size());
  return obs;
}

TEST(Estimator, MissingModalityGivesAnInvalidEstimateWithTheReason) {
  const SensorRig rig = SensorRig::paper_default();
  RangeCentroid est("rc", {}, rig);
  const Estimate e = est.estimate(Observation{});
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(e.invalid_reason, "missing modality: acoustic");
  EXPECT_EQ(e.reason, InvalidReason::kMissingModality);
  EXPECT_GE(e.timings.total_ms, 0.0);
}

TEST(Estimator, ANonFiniteTimeIsBadInput) {
  const SensorRig rig = SensorRig::paper_default();
  RangeCentroid est("rc", {}, rig);
  Observation o = with_ranges({NAN, 1.0, 1.0, NAN});
  o.t_s = NAN;
  const Estimate e = est.estimate(o);
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(e.reason, InvalidReason::kBadInput);
  EXPECT_EQ(e.invalid_reason, "observation time is not finite");
}

TEST(Estimator, ThrowingImplementationBecomesInvalidNotACrash) {
  Throwing t;
  const Estimate e = t.estimate(Observation{});
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.invalid_reason.find("boom"), std::string::npos);
  EXPECT_EQ(e.reason, InvalidReason::kInternalError);
  EXPECT_TRUE(e.internal_error());
}

TEST(Estimator, InvalidDefaultsToNotDetectedAndValidCarriesNoCode) {
  EXPECT_EQ(Estimate::invalid("no echo").reason, InvalidReason::kNotDetected);
  EXPECT_EQ(Estimate::invalid("NaN", InvalidReason::kBadInput).reason, InvalidReason::kBadInput);
  EXPECT_FALSE(Estimate::invalid("no echo").internal_error());
  const SensorRig rig = SensorRig::paper_default();
  RangeCentroid est("rc", {}, rig);
  const Estimate e = est.estimate(with_ranges({NAN, 1.0, 1.0, NAN}));
  ASSERT_TRUE(e.valid);
  EXPECT_EQ(e.reason, InvalidReason::kNone);
  const Estimate none = est.estimate(with_ranges({NAN, NAN, NAN, NAN}));
  EXPECT_EQ(none.reason, InvalidReason::kNotDetected);
  EXPECT_STREQ(to_string(InvalidReason::kInternalError), "internal_error");
}

TEST(Estimator, EstimatesFromData) {
  const SensorRig rig = SensorRig::paper_default();
  RangeCentroid est("rc", {}, rig);
  const Estimate e = est.estimate(with_ranges({NAN, 1.0, 1.0, NAN}));
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.position_world_m.x(), 1.0, 1e-9);  // the two inner beams are symmetric
  EXPECT_GT(e.position_world_m.y(), 1.45);
  const Estimate none = est.estimate(with_ranges({NAN, NAN, NAN, NAN}));
  EXPECT_FALSE(none.valid);
  EXPECT_EQ(none.invalid_reason, "no ranger heard an echo");
}

TEST(EstimatorRegistry, ANonScalarNameOrKeyIsAConfigError) {
  const auto reg = make_registry();
  const SensorRig rig = SensorRig::paper_default();
  EXPECT_THROW(reg.create(config::load_string("type: range_centroid\nname: [a, b]\n", "exp.yaml"), rig, "exp.yaml"),
               ConfigError);
  EXPECT_THROW(reg.create(config::load_string("type: range_centroid\n? [scale]\n: 2\n", "exp.yaml"), rig, "exp.yaml"),
               ConfigError);
}

TEST(EstimatorRegistry, BuildsByTypeWithNameAndOptions) {
  const auto reg = make_registry();
  const SensorRig rig = SensorRig::paper_default();
  auto est = reg.create(config::load_string("type: range_centroid\nname: mine\nscale: 2\n", "exp.yaml"), rig, "exp.yaml",
                        "estimators[0]");
  EXPECT_EQ(est->name(), "mine");
  EXPECT_EQ(est->required(), Modalities(Modality::kAcoustic));
  EXPECT_EQ(reg.types(), std::vector<std::string>{"range_centroid"});
}

TEST(EstimatorRegistry, UnknownTypeAndBadOptionsNameTheKey) {
  const auto reg = make_registry();
  const SensorRig rig = SensorRig::paper_default();
  try {
    reg.create(config::load_string("type: kalman\n", "exp.yaml"), rig, "exp.yaml", "estimators[1]");
    FAIL();
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("exp.yaml:1:7: estimators[1].type: unknown estimator type 'kalman' (known: range_centroid)"),
              std::string::npos)
        << w;
  }
  try {
    reg.create(config::load_string("type: range_centroid\nscael: 2\n", "exp.yaml"), rig, "exp.yaml", "estimators[0]");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("estimators[0].scael: unknown key"), std::string::npos) << e.what();
  }
  EXPECT_THROW(reg.create(config::load_string("name: x\n", "exp.yaml"), rig, "exp.yaml"), ConfigError);
  EstimatorRegistry dup = make_registry();
  EXPECT_THROW(dup.add("range_centroid", "", nullptr), ConfigError);
}

// A directory for one test, removed at its end.
struct ScratchDir {
  std::filesystem::path path;
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = std::filesystem::temp_directory_path() /
           ("trifuse_core_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path / "saved");
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream((path / name).string()) << text;
    return (path / name).string();
  }
};

TEST(EstimatorRegistry, BuildsASavedEstimatorFromItsFileRelativeToTheConfigThatNamesIt) {
  const auto reg = make_registry();
  const SensorRig rig = SensorRig::paper_default();
  const ScratchDir dir;
  dir.write("saved/estimator.yaml", "# saved by trifuse fit\ntype: range_centroid\nname: fitted\nscale: 2\n");
  const std::string experiment = (dir.path / "exp.yaml").string();
  auto saved = reg.create(config::load_string("file: saved/estimator.yaml\n", experiment), rig, experiment, "estimators[0]");
  auto direct = reg.create(config::load_string("type: range_centroid\nscale: 2\n", "exp.yaml"), rig, "exp.yaml");
  auto other = reg.create(config::load_string("type: range_centroid\n", "exp.yaml"), rig, "exp.yaml");
  EXPECT_EQ(saved->name(), "fitted");
  const Observation obs = with_ranges({1.0, 1.1, 1.2, 1.3});
  EXPECT_EQ(saved->estimate(obs).position_world_m, direct->estimate(obs).position_world_m);
  EXPECT_NE(saved->estimate(obs).position_world_m, other->estimate(obs).position_world_m);
  auto renamed = reg.create(config::load_string("{file: saved/estimator.yaml, name: again}", experiment), rig, experiment);
  EXPECT_EQ(renamed->name(), "again");
}

// A config saved before an option existed lacks it: absent_options lists what the type's
// registered defaults have and the config does not, key by key through nested mappings and into
// a strategy's inline members, with the default each takes; a default that is null (an unset
// optional) is not missing.
TEST(EstimatorRegistry, AbsentOptionsAreTheDefaultsASavedConfigLacks) {
  EstimatorRegistry reg = make_registry();
  const auto none = [](const EstimatorSpec&) -> std::unique_ptr<Estimator> { return nullptr; };
  reg.add("with_defaults", "test", none,
          [] { return config::load_string("{a: 1, b: {c: 2, d: [1, 2]}, unset: null, members: []}", "defaults"); });
  reg.add("strategy", "test", none);  // no defaults: only its members are checked
  const auto absent = [&](const std::string& yaml) { return reg.absent_options(config::load_string(yaml, "saved.yaml")); };
  using List = std::vector<std::string>;
  EXPECT_EQ(absent("{type: with_defaults, b: {c: 3}}"), (List{"a: 1", "b.d: [1, 2]"}));
  EXPECT_EQ(absent("{type: with_defaults, name: n, a: 5, b: {c: 3, d: []}}"), List{});
  EXPECT_EQ(absent("{type: with_defaults, a: 5, b: 7}"), List{});  // a wrong shape is the options' own error
  EXPECT_EQ(absent("{type: range_centroid}"), List{});                // registered without defaults
  EXPECT_EQ(absent("{type: strategy, member: {type: with_defaults, a: 1, b: {c: 1, d: []}},"
                   " members: [{type: with_defaults, b: {c: 1, d: []}}, {type: range_centroid}]}"),
            (List{"members[0].a: 1"}));
  EXPECT_EQ(absent("{type: unknown_type}"), List{});
  EXPECT_EQ(absent("[1, 2]"), List{});
}

TEST(EstimatorRegistry, ASavedEstimatorThatIsMissingBrokenOrGivenOtherKeysIsAConfigErrorNamingIt) {
  const auto reg = make_registry();
  const SensorRig rig = SensorRig::paper_default();
  const ScratchDir dir;
  const std::string experiment = (dir.path / "exp.yaml").string();
  auto error_of = [&](const std::string& node) {
    try {
      reg.create(config::load_string(node, experiment), rig, experiment, "estimators[2]");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("{file: nowhere.yaml}").find("nowhere.yaml"), std::string::npos) << error_of("{file: nowhere.yaml}");
  dir.write("list.yaml", "[1, 2]\n");
  EXPECT_NE(error_of("{file: list.yaml}").find("list.yaml: expected an estimator config"), std::string::npos)
      << error_of("{file: list.yaml}");
  EXPECT_NE(error_of("{file: list.yaml, scale: 3}").find("estimators[2].scale: unknown key"), std::string::npos)
      << error_of("{file: list.yaml, scale: 3}");
  EXPECT_NE(error_of("{file: [a]}").find("estimators[2].file: expected a path"), std::string::npos);
  dir.write("bad.yaml", "type: range_centroid\nscale: -1\n");
  EXPECT_NE(error_of("{file: bad.yaml}").find("scale: must be > 0"), std::string::npos) << error_of("{file: bad.yaml}");
  dir.write("reference.yaml", "file: reference.yaml\n");  // a saved config is an estimator, not a reference
  EXPECT_NE(error_of("{file: reference.yaml}").find("expected an estimator config"), std::string::npos)
      << error_of("{file: reference.yaml}");
}

TEST(Estimator, AnEstimatorThatDoesNotSayHowToSaveItselfReturnsANullConfig) {
  const SensorRig rig = SensorRig::paper_default();
  RangeCentroid e("c", {}, rig);
  EXPECT_TRUE(e.fitted_config("/nonexistent").IsNull());
}

TEST(Modalities, SetOperations) {
  const Modalities m = Modality::kCamera | Modality::kPressure;
  EXPECT_TRUE(m.contains(Modality::kCamera));
  EXPECT_FALSE(m.contains(Modality::kAcoustic));
  EXPECT_TRUE(Modalities::all().contains_all(m));
  EXPECT_FALSE(m.contains_all(Modalities::all()));
  EXPECT_EQ(m.to_string(), "camera+pressure");
  EXPECT_EQ(Modalities().to_string(), "none");
  EXPECT_EQ(m & (Modality::kPressure | Modality::kAcoustic), Modalities(Modality::kPressure));
  EXPECT_TRUE((m & Modality::kAcoustic).empty());
}

TEST(Estimator, AValidEstimateNamesTheModalitiesItCameFromAndAnInvalidOneNone) {
  const SensorRig rig = SensorRig::paper_default();
  RangeCentroid est("rc", {}, rig);
  Observation obs = with_ranges({NAN, 1.0, 1.0, NAN});
  obs.pressure = PressureWindow{};  // carried, but the estimator does not read it
  const Estimate e = est.estimate(obs);
  ASSERT_TRUE(e.valid);
  EXPECT_EQ(e.modalities, Modalities(Modality::kAcoustic)) << e.modalities.to_string();
  EXPECT_TRUE(est.estimate(with_ranges({NAN, NAN, NAN, NAN})).modalities.empty());
}

TEST(Direction, PaperCodesAndThresholds) {
  EXPECT_EQ(classify_direction(0.25), Direction::kLeft);
  EXPECT_EQ(classify_direction(0.2500001), Direction::kStraight);
  EXPECT_EQ(classify_direction(0.75), Direction::kRight);
  EXPECT_EQ(direction_scalar(*parse_direction("R")), 1.0);
  EXPECT_FALSE(parse_direction("X").has_value());
}

}  // namespace
}  // namespace trifuse
