// Estimator::fitted_config for every registered type: an estimator fitted on part of the small
// dataset, saved as trifuse fit saves it and built again through the registry ({file: ...}),
// answers exactly as the fitted one on every frame, also after the loaded one is fitted again on
// other frames (it keeps what it was saved with); what it saves lacks none of its options.
#include <gtest/gtest.h>

#include "eval_fixtures.hpp"
#include "registered_estimators.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/data/dataset_source.hpp"
#include "trifuse/eval/fit_run.hpp"

namespace trifuse::eval {
namespace {

data::DatasetSource frames_of(const data::DatasetReader& reader, std::vector<std::size_t> frames) {
  const std::vector<std::string> ids = reader.case_ids();
  return data::DatasetSource(reader, ids, std::vector<std::vector<std::size_t>>(ids.size(), frames));
}

// Per frame of every case in order (reset between cases): the first difference, "" when none.
std::vector<std::string> differences(Estimator& a, Estimator& b, const data::DatasetReader& reader, int& valid) {
  std::vector<std::string> out;
  valid = 0;
  for (const auto& id : reader.case_ids()) {
    const auto c = reader.open_case(id);
    a.reset();
    b.reset();
    for (std::size_t f = 0; f < c.frame_count(); ++f) {
      const Observation obs = c.observation(f);
      const Estimate ea = a.estimate(obs);
      valid += ea.valid ? 1 : 0;
      out.push_back(estimate_difference(ea, b.estimate(obs)));
      if (!out.back().empty()) out.back() = id + " frame " + std::to_string(f) + ": " + out.back();
    }
  }
  return out;
}

class SavedEstimator : public ::testing::TestWithParam<std::string> {};

TEST_P(SavedEstimator, LoadsBackAndAnswersAsTheFittedOneEvenWhenFittedAgain) {
  // Without the geometry and learned layers a strategy's members are the tests' own estimator,
  // which is not saved: there is nothing of the strategy to save either.
  if (testing::strategy_types().count(GetParam()) && testing::registered_types().size() == testing::strategy_types().size())
    GTEST_SKIP() << "built without an estimator layer that gives a strategy savable members";
  const data::DatasetReader reader(testing::small_dataset_dir());
  const SensorRig& rig = reader.header().rig;
  auto fitted = testing::make_registered(GetParam(), rig);
  fitted->fit(frames_of(reader, {0, 1, 2, 3}));
  const testing::TempDir dir;
  const YAML::Node config = fitted->fitted_config(dir.str());
  ASSERT_TRUE(config.IsMap()) << GetParam() << " cannot be saved";
  EXPECT_EQ(config["name"].as<std::string>(), fitted->name());
  testing::write_text(dir.sub("estimator.yaml"), config::dump(config));
  // What it saves is complete: nothing that loading it would fill in with a default. And the type
  // registered its defaults (a bare {type} lacks them), so a file saved by an older trifuse,
  // before an option existed, is reported when loaded.
  EXPECT_EQ(builtin_registry().absent_options(config), std::vector<std::string>{}) << GetParam();
  YAML::Node bare;
  bare["type"] = config["type"];
  EXPECT_FALSE(builtin_registry().absent_options(bare).empty()) << GetParam();

  YAML::Node ref;
  ref["file"] = "estimator.yaml";
  auto loaded = builtin_registry().create(ref, rig, dir.sub("experiment.yaml"), "estimators[0]");
  EXPECT_EQ(loaded->name(), fitted->name());
  loaded->fit(frames_of(reader, {1, 2}));  // keeps the saved calibration
  int valid = 0;
  for (const auto& d : differences(*fitted, *loaded, reader, valid)) EXPECT_EQ(d, "") << GetParam();
  RecordProperty("valid", valid);
}

// The round trip above is not vacuous: fitting changes what these estimators answer (stereo needs
// more frames than the small dataset has to calibrate: tests/geometry checks its calibration key).
TEST(SavedEstimator, FittingChangesTheAnswersOfTheCalibratedTypes) {
  const data::DatasetReader reader(testing::small_dataset_dir());
  const SensorRig& rig = reader.header().rig;
  for (const std::string type : {"acoustic_trilateration", "wake_fit", "learned_net"}) {
    if (!builtin_registry().contains(type)) continue;
    auto fitted = testing::make_registered(type, rig);
    auto fresh = testing::make_registered(type, rig);
    fitted->fit(frames_of(reader, {0, 1, 2, 3}));
    int valid = 0;
    std::size_t changed = 0;
    for (const auto& d : differences(*fitted, *fresh, reader, valid)) changed += d.empty() ? 0 : 1;
    EXPECT_GT(changed, 0u) << type;
  }
}

// A saved pipeline whose member names the pipeline's own file is refused, not followed forever.
TEST(SavedEstimator, ASavedPipelineNamingItselfIsAConfigError) {
  const testing::TempDir dir;
  testing::write_text(dir.sub("loop.yaml"), "type: gated\nname: loop\nmembers: [{file: loop.yaml}]\n");
  YAML::Node ref;
  ref["file"] = "loop.yaml";
  try {
    builtin_registry().create(ref, SensorRig::paper_default(), dir.sub("experiment.yaml"), "estimators[0]");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nest more than 8 deep"), std::string::npos) << e.what();
  }
}

// A saved file that this trifuse cannot read (here: an option it does not have) is reported with
// the problem's file, line and key, and with who wrote it when its header says another trifuse did.
TEST(SavedEstimator, ALoadErrorSaysWhichTrifuseWroteTheFile) {
  TRIFUSE_SKIP_WITHOUT_GEOMETRY();
  const testing::TempDir dir;
  const std::string body = "type: acoustic_trilateration\nname: acoustic\noption_from_the_future: 1\n";
  testing::write_text(dir.sub("other.yaml"),
                      "# acoustic, fitted by trifuse fit on the paper of quick\n# by trifuse 9.9.9 (0000000). Load it "
                      "with {file: <this file>}\n" + body);
  testing::write_text(dir.sub("bare.yaml"), body);
  const auto message = [&](const std::string& file) {
    YAML::Node ref;
    ref["file"] = file;
    try {
      builtin_registry().create(ref, SensorRig::paper_default(), dir.sub("experiment.yaml"), "estimators[0]");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string other = message("other.yaml"), bare = message("bare.yaml");
  EXPECT_NE(other.find("other.yaml:5"), std::string::npos) << other;
  EXPECT_NE(other.find("option_from_the_future"), std::string::npos) << other;
  EXPECT_NE(other.find("saved by trifuse 9.9.9 (0000000), read by trifuse "), std::string::npos) << other;
  EXPECT_NE(bare.find("option_from_the_future"), std::string::npos) << bare;
  EXPECT_EQ(bare.find("saved by"), std::string::npos) << bare;
}

INSTANTIATE_TEST_SUITE_P(AllRegistered, SavedEstimator, ::testing::ValuesIn(testing::registered_types()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SavedEstimator);

}  // namespace
}  // namespace trifuse::eval
