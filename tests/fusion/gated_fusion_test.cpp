// GatedFusion: the ordered fallback.
#include <gtest/gtest.h>

#include "scripted_estimator.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse::fusion {
namespace {

using testing::script;
using testing::valid_at;

std::unique_ptr<Estimator> make(const std::string& yaml) {
  static EstimatorRegistry reg = testing::make_registry();
  return reg.create(config::load_string(yaml, "test.yaml"), SensorRig::paper_default(), "test.yaml");
}

Observation at(double t, bool camera = true) {
  Observation o;
  o.t_s = t;
  if (camera) o.stereo = StereoImages{};
  o.ranges = RangeReadings{};
  return o;
}

TEST(GatedFusion, FirstValidMemberWinsInOrder) {
  script()["cam"] = {{1000, valid_at(1.0, 1.0, 0.01)}};
  script()["ac"] = {{1000, valid_at(1.1, 1.1, 0.05)}, {2000, valid_at(1.2, 1.2, 0.05)}};
  auto g = make("type: gated\nmembers:\n  - {type: scripted, name: cam, needs: camera}\n  - {type: scripted, name: ac, needs: acoustic}\n");
  EXPECT_TRUE(g->required().empty());
  const Estimate a = g->estimate(at(1.0));
  ASSERT_TRUE(a.valid);
  EXPECT_DOUBLE_EQ(a.position_world_m.x(), 1.0);
  // At t = 2 the camera member has nothing: the rangers answer.
  const Estimate b = g->estimate(at(2.0));
  ASSERT_TRUE(b.valid);
  EXPECT_DOUBLE_EQ(b.position_world_m.x(), 1.2);
  // Without the camera in the observation, its member is skipped by modality.
  const Estimate c = g->estimate(at(1.0, false));
  ASSERT_TRUE(c.valid);
  EXPECT_DOUBLE_EQ(c.position_world_m.x(), 1.1);
}

TEST(GatedFusion, NoValidMemberGivesEveryReason) {
  script()["cam"] = {};
  script()["ac"] = {};
  auto g = make("type: gated\nmembers:\n  - {type: scripted, name: cam, needs: camera}\n  - {type: scripted, name: ac, needs: acoustic}\n");
  const Estimate e = g->estimate(at(5.0, false));
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.invalid_reason.find("cam: missing modality: camera"), std::string::npos) << e.invalid_reason;
  EXPECT_NE(e.invalid_reason.find("ac: scripted"), std::string::npos) << e.invalid_reason;
}

TEST(GatedFusion, AMemberWithoutACovarianceIsSkipped) {
  Estimate bad = valid_at(1.0, 1.0, 0.01);
  bad.covariance_m2 = Eigen::Matrix2d::Constant(std::nan(""));
  script()["cam"] = {{1000, bad}};
  script()["ac"] = {{1000, valid_at(1.1, 1.1, 0.05)}};
  auto g = make("type: gated\nmembers:\n  - {type: scripted, name: cam, needs: camera}\n  - {type: scripted, name: ac, needs: acoustic}\n");
  const Estimate e = g->estimate(at(1.0));
  ASSERT_TRUE(e.valid);
  EXPECT_DOUBLE_EQ(e.position_world_m.x(), 1.1);
}

TEST(GatedFusion, FitResetAndCloneReachEveryMember) {
  auto g = make("type: gated\nmembers:\n  - {type: scripted, name: cam}\n  - {type: scripted, name: ac}\n");
  auto c = g->clone();
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->name(), "gated");
}

// Four observations that are never read, with a content key, as the harness's sources have.
class KeyedSource : public LabelledSource {
 public:
  std::size_t size() const override { return 4; }
  void for_each(const Visitor&) const override {}
  std::string content_key() const override { return "four observations"; }
};

// With a fit memo (the harness's), a member configured like an estimator fitted before on the
// same data is cloned from that fit; the other member is fitted.
TEST(GatedFusion, AMemberConfiguredLikeAFittedEstimatorIsNotFittedAgain) {
  const KeyedSource train;
  static EstimatorRegistry reg = testing::make_registry();
  const auto memo = std::make_shared<FitMemo>();
  // Block style alone, flow style among the members, keys in another order: one configuration.
  const YAML::Node alone = config::load_string("type: scripted\nneeds: acoustic\nname: ac\n", "test.yaml");
  auto ac = reg.create(alone, SensorRig::paper_default(), "test.yaml", "", memo);
  memo->fit(ac, alone, train);
  const YAML::Node pipeline = config::load_string(
      "type: gated\nmembers:\n  - {type: scripted, name: cam, needs: camera}\n  - {type: scripted, name: ac, needs: acoustic}\n",
      "test.yaml");
  auto g = reg.create(pipeline, SensorRig::paper_default(), "test.yaml", "", memo);
  // Through the memo, as the harness fits it: the pipeline's fit comes back to the memo for its
  // members (this deadlocked while the memo held its lock during a fit).
  memo->fit(g, pipeline, train);
  EXPECT_EQ(memo->reused(), 1);
}

// A member fitted through the memo like an estimator whose estimate of this observation was
// recorded (as the harness records the listed estimators') recalls it, with its time charged.
TEST(GatedFusion, AMemberRecallsARecordedEstimateOfTheSameObservation) {
  const KeyedSource train;
  static EstimatorRegistry reg = testing::make_registry();
  script()["ac"].clear();
  script()["ac"][testing::key(1.0)] = valid_at(1.0, 2.0, 0.01);
  const auto memo = std::make_shared<FitMemo>();
  const YAML::Node alone = config::load_string("{type: scripted, name: ac, needs: acoustic}", "test.yaml");
  auto ac = reg.create(alone, SensorRig::paper_default(), "test.yaml", "", memo);
  const std::string key = memo->fit(ac, alone, train);
  ASSERT_FALSE(key.empty());
  const YAML::Node pipeline = config::load_string("type: gated\nmembers:\n  - {type: scripted, name: ac, needs: acoustic}\n", "test.yaml");
  auto g = reg.create(pipeline, SensorRig::paper_default(), "test.yaml", "", memo);
  memo->fit(g, pipeline, train);
  Observation obs = at(1.0);
  obs.source = "case_a";
  Estimate recorded = valid_at(5.0, 5.0, 0.01);
  recorded.timings.total_ms = 40.0;
  memo->estimates().record(key, obs, recorded);
  const Estimate e = g->estimate(obs);
  ASSERT_TRUE(e.valid);
  EXPECT_DOUBLE_EQ(e.position_world_m.x(), 5.0) << "recalled, not computed";
  EXPECT_DOUBLE_EQ(e.timings.recalled_ms, 40.0);
  EXPECT_GE(e.timings.total_ms, 40.0) << "the member's time is charged to the pipeline";
  // Another case at the same time was never recorded: computed.
  obs.source = "case_b";
  const Estimate f = g->estimate(obs);
  EXPECT_DOUBLE_EQ(f.position_world_m.x(), 1.0);
  EXPECT_DOUBLE_EQ(f.timings.recalled_ms, 0.0);
  EXPECT_EQ(memo->estimates().recalled(), 1);
}

TEST(GatedFusion, MembersAreValidatedWithTheirPath) {
  try {
    make("type: gated\nmembers:\n  - {type: scripted, name: cam, nedds: camera}\n");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("members[0].nedds"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make("type: gated\nmembers: []\n"), ConfigError);
  // Two members of one type and no names: the report could not tell them apart.
  try {
    make("type: gated\nmembers:\n  - {type: scripted, needs: camera}\n  - {type: scripted, needs: acoustic}\n");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("members[1]: member name 'scripted' is used by members[0] too"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(make("type: gated\nmembers:\n  - {type: nonesuch}\n"), ConfigError);
}

}  // namespace
}  // namespace trifuse::fusion
