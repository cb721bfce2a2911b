// CovarianceWeightedFusion: information-form combination and Mahalanobis gating.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "scripted_estimator.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/fusion/covariance_weighted_fusion.hpp"

namespace trifuse::fusion {
namespace {

using testing::script;
using testing::valid_at;

TEST(CovarianceWeighted, InformationFormByHand) {
  WeightedPosition a{{1.0, 2.0}, Eigen::Vector2d(0.01, 0.04).asDiagonal()};
  WeightedPosition b{{1.2, 2.2}, Eigen::Vector2d(0.04, 0.01).asDiagonal()};
  const WeightedPosition f = combine_information({a, b});
  // Per axis: x = (1.0/0.01 + 1.2/0.04) / (1/0.01 + 1/0.04) = 1.04; y = 2.16; var = 0.008.
  EXPECT_NEAR(f.position_m.x(), 1.04, 1e-12);
  EXPECT_NEAR(f.position_m.y(), 2.16, 1e-12);
  EXPECT_NEAR(f.covariance_m2(0, 0), 0.008, 1e-12);
  EXPECT_NEAR(f.covariance_m2(1, 1), 0.008, 1e-12);
  EXPECT_NEAR(f.covariance_m2(0, 1), 0.0, 1e-15);
}

TEST(CovarianceWeighted, GatingDropsTheOutlierOfThree) {
  const Eigen::Matrix2d C = Eigen::Matrix2d::Identity() * 0.0001;  // 1 cm
  std::vector<WeightedPosition> items = {{{1.00, 2.00}, C}, {{1.01, 2.00}, C}, {{1.50, 2.00}, C}};
  EXPECT_EQ(gate_members(items, 9.21), (std::vector<std::size_t>{0, 1}));
  // Two that disagree: the first is kept.
  EXPECT_EQ(gate_members({items[0], items[2]}, 9.21), (std::vector<std::size_t>{0}));
  // ... also when the two distances differ by rounding only (unequal, correlated covariances:
  // a network and a wake fit 0.97 m apart on the quick profile, x040_y090_L frame 29).
  Eigen::Matrix2d Cn, Cw;
  Cn << 0.0016342, -0.000133353, -0.000133353, 0.00361247;
  Cw << 0.0221341, 0.00348848, 0.00348848, 0.0810858;
  EXPECT_EQ(gate_members({{{0.413362, 0.814529}, Cn}, {{0.98998, 1.60822}, Cw}}, 9.21), (std::vector<std::size_t>{0}));
  EXPECT_EQ(gate_members({{{0.98998, 1.60822}, Cw}, {{0.413362, 0.814529}, Cn}}, 9.21), (std::vector<std::size_t>{0}));
  // Agreeing members all stay.
  EXPECT_EQ(gate_members({items[0], items[1]}, 9.21).size(), 2u);
}

TEST(CovarianceWeighted, FusesMembersAndTheirDirections) {
  static EstimatorRegistry reg = testing::make_registry();
  script()["a"] = {{1000, valid_at(1.0, 2.0, 0.1, {0.6, 0.3, 0.1})}};
  script()["b"] = {{1000, valid_at(1.0, 2.2, 0.1, {0.6, 0.2, 0.2})}};
  script()["c"] = {{1000, Estimate::invalid("no data")}};
  auto e = reg.create(config::load_string("type: covariance_weighted\nmembers: [{type: scripted, name: a}, "
                                          "{type: scripted, name: b}, {type: scripted, name: c}]\n", "t.yaml"),
                      SensorRig::paper_default(), "t.yaml");
  Observation o;
  o.t_s = 1.0;
  const Estimate f = e->estimate(o);
  ASSERT_TRUE(f.valid) << f.invalid_reason;
  EXPECT_NEAR(f.position_world_m.y(), 2.1, 1e-12);
  EXPECT_NEAR(f.covariance_m2(0, 0), 0.005, 1e-12);
  // Product of (0.6, 0.3, 0.1) and (0.6, 0.2, 0.2): (0.36, 0.06, 0.02) / 0.44.
  EXPECT_NEAR(f.direction_prob[0], 0.36 / 0.44, 1e-12);
  EXPECT_NEAR(f.d, 0.5 * 0.06 / 0.44 + 0.02 / 0.44, 1e-12);
  o.t_s = 2.0;
  EXPECT_FALSE(e->estimate(o).valid);
}

TEST(CovarianceWeighted, NamesTheModalitiesOfTheMembersItKept) {
  static EstimatorRegistry reg = testing::make_registry();
  script()["cam"] = {{1000, valid_at(1.0, 2.0, 0.01)}, {2000, valid_at(1.0, 2.0, 0.01)}};
  script()["sonar"] = {{1000, valid_at(1.0, 2.01, 0.01)}, {2000, valid_at(1.5, 2.0, 0.01)}};
  auto e = reg.create(config::load_string("type: covariance_weighted\nmembers: [{type: scripted, name: cam, needs: camera}, "
                                          "{type: scripted, name: sonar, needs: acoustic}]\n", "t.yaml"),
                      SensorRig::paper_default(), "t.yaml");
  Observation o;
  o.stereo = StereoImages{};
  o.ranges = RangeReadings{};
  o.pressure = PressureWindow{};
  o.t_s = 1.0;
  const Estimate both = e->estimate(o);
  ASSERT_TRUE(both.valid) << both.invalid_reason;
  EXPECT_EQ(both.modalities, Modality::kCamera | Modality::kAcoustic) << both.modalities.to_string();
  o.t_s = 2.0;  // 50 cm apart at 1 cm: the sonar is gated out, and its modality with it
  const Estimate one = e->estimate(o);
  ASSERT_TRUE(one.valid) << one.invalid_reason;
  EXPECT_EQ(one.modalities, Modalities(Modality::kCamera)) << one.modalities.to_string();
}

}  // namespace
}  // namespace trifuse::fusion
