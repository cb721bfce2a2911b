// CaseReader: observations (ranges, ages, pressure windows), baseline and truth interpolation,
// checked against values computed by hand from the synthetic dataset of test_dataset.hpp.
#include "trifuse/data/case_reader.hpp"

#include "data/test_dataset.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/data/dataset_reader.hpp"

namespace trifuse::data {
namespace {

using namespace trifuse::data::testing;

class CaseReaderTest : public ::testing::Test {
 protected:
  void SetUp() override { write_small_dataset(tmp_.str(), ImageFormat::kPng); }
  CaseReader open(const std::string& id) const { return DatasetReader(tmp_.str()).open_case(id); }
  TempDir tmp_;
};

TEST_F(CaseReaderTest, BaselineIsMeanOfStillRows) {
  const CaseReader c0 = open("c0");
  ASSERT_TRUE(c0.has_baseline());
  const Eigen::VectorXd b = c0.baseline_pa();
  ASSERT_EQ(b.size(), 9);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(b[k], 101325.0 + 100.0 * k, 1e-9);
  const CaseReader c2 = open("c2");
  EXPECT_FALSE(c2.has_baseline());
  EXPECT_THROW(c2.baseline_pa(), DataError);
}

TEST_F(CaseReaderTest, RangesAreLatestPingPerRangerWithAge) {
  const CaseReader c0 = open("c0");
  ObservationOptions o;
  o.load_images = false;
  const Observation obs = c0.observation(0, o);  // t = 2.0
  EXPECT_EQ(obs.t_s, 2.0);
  EXPECT_EQ(obs.source, "c0");
  EXPECT_FALSE(obs.stereo.has_value());
  ASSERT_TRUE(obs.ranges.has_value());
  const auto& r = *obs.ranges;
  ASSERT_EQ(r.range_m.size(), 4);
  // Latest pings at or before 2.0 s: i = 40 (sensor 0), 37 (1), 38 (2, no echo), 39 (3).
  EXPECT_DOUBLE_EQ(r.range_m[0], range_of_ping(40));
  EXPECT_NEAR(r.age_s[0], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.range_m[1], range_of_ping(37));
  EXPECT_NEAR(r.age_s[1], 0.15, 1e-12);
  EXPECT_TRUE(std::isnan(r.range_m[2]));
  EXPECT_NEAR(r.age_s[2], 0.10, 1e-12);  // pinged, heard no echo
  EXPECT_DOUBLE_EQ(r.range_m[3], range_of_ping(39));
  EXPECT_NEAR(r.age_s[3], 0.05, 1e-12);

  const Observation later = c0.observation(2, o);  // t = 2.5: pings 48, 49, 50, 47
  EXPECT_DOUBLE_EQ(later.ranges->range_m[0], range_of_ping(48));
  EXPECT_DOUBLE_EQ(later.ranges->range_m[1], range_of_ping(49));
  EXPECT_DOUBLE_EQ(later.ranges->range_m[2], range_of_ping(50));
  EXPECT_DOUBLE_EQ(later.ranges->range_m[3], range_of_ping(47));
  EXPECT_NEAR(later.ranges->age_s[3], 0.15, 1e-12);
}

TEST_F(CaseReaderTest, ThePingsBeforeTheLatestComeNewestFirstWhileFresh) {
  const CaseReader c0 = open("c0");
  ObservationOptions o;
  o.load_images = false;
  const RangeReadings r = *c0.observation(0, o).ranges;  // t = 2.0, each ranger pinged every 0.2 s
  ASSERT_EQ(r.previous_range_m.rows(), 4);
  ASSERT_EQ(r.previous_range_m.cols(), 2);
  ASSERT_EQ(r.previous_age_s.rows(), 4);
  ASSERT_EQ(r.previous_age_s.cols(), 2);
  // Sensor 0: latest ping 40, then 36 and 32; sensor 2: 38 (no echo), then 34 and 30.
  EXPECT_DOUBLE_EQ(r.previous_range_m(0, 0), range_of_ping(36));
  EXPECT_NEAR(r.previous_age_s(0, 0), 0.20, 1e-12);
  EXPECT_DOUBLE_EQ(r.previous_range_m(0, 1), range_of_ping(32));
  EXPECT_NEAR(r.previous_age_s(0, 1), 0.40, 1e-12);
  EXPECT_DOUBLE_EQ(r.previous_range_m(2, 0), range_of_ping(34));
  // Sensor 1: 37, then 33 (0.35 s old); 29 is 0.55 s old, beyond the default 0.5 s: no ping.
  EXPECT_DOUBLE_EQ(r.previous_range_m(1, 0), range_of_ping(33));
  EXPECT_TRUE(std::isnan(r.previous_range_m(1, 1)));
  EXPECT_TRUE(std::isnan(r.previous_age_s(1, 1)));
  // A ping older than max_range_age_s is no ping: with 0.3 s only the first previous one is left.
  o.max_range_age_s = 0.3;
  const RangeReadings fresh = *c0.observation(0, o).ranges;
  EXPECT_DOUBLE_EQ(fresh.previous_range_m(0, 0), range_of_ping(36));
  EXPECT_TRUE(std::isnan(fresh.previous_range_m(0, 1)));
  EXPECT_TRUE(std::isnan(fresh.previous_age_s(0, 1)));
  o.range_history_pings = 0;
  EXPECT_EQ(c0.observation(0, o).ranges->previous_range_m.size(), 0);
  o.range_history_pings = -1;
  EXPECT_FALSE(o.validate().empty());
}

TEST_F(CaseReaderTest, StaleRangerReadsNaNUnlessAgeAllows) {
  const CaseReader c1 = open("c1");
  ObservationOptions o;
  o.load_images = false;
  const Observation obs = c1.observation(0, o);  // t = 2.0; ranger 3 last pinged at 0.95 s
  ASSERT_TRUE(obs.ranges.has_value());
  EXPECT_TRUE(std::isnan(obs.ranges->range_m[3]));
  EXPECT_TRUE(std::isnan(obs.ranges->age_s[3]));
  EXPECT_DOUBLE_EQ(obs.ranges->range_m[0], range_of_ping(40));
  o.max_range_age_s = 2.0;
  const Observation lenient = c1.observation(0, o);
  EXPECT_DOUBLE_EQ(lenient.ranges->range_m[3], range_of_ping(19));
  EXPECT_NEAR(lenient.ranges->age_s[3], 1.05, 1e-12);
  // c2 has no pings at all: no ranges.
  EXPECT_FALSE(open("c2").observation(0, o).ranges.has_value());
}

TEST_F(CaseReaderTest, PressureWindowSubtractsBaseline) {
  const CaseReader c0 = open("c0");
  ObservationOptions o;
  o.load_images = false;
  o.pressure_window_samples = 4;
  o.pressure_period_s = 0.5;
  const Observation obs = c0.observation(0, o);  // t = 2.0: columns at 0.5, 1.0, 1.5, 2.0 s
  ASSERT_TRUE(obs.pressure.has_value());
  const auto& w = *obs.pressure;
  EXPECT_EQ(w.period_s, 0.5);
  EXPECT_EQ(w.t_end_s, 2.0);
  ASSERT_EQ(w.p_rel_pa.rows(), 9);
  ASSERT_EQ(w.p_rel_pa.cols(), 4);
  for (int k = 0; k < 9; ++k) {
    EXPECT_NEAR(w.p_rel_pa(k, 0), 1.0, 1e-9);            // row 5: still, +1
    EXPECT_NEAR(w.p_rel_pa(k, 1), 50.0 + k, 1e-9);       // row 10
    EXPECT_NEAR(w.p_rel_pa(k, 2), 75.0 + k, 1e-9);       // row 15 (at 1.5000000000000002 s)
    EXPECT_NEAR(w.p_rel_pa(k, 3), 100.0 + k, 1e-9);      // row 20
  }
  const Observation obs1 = c0.observation(1, o);  // t = 2.25: 0.75, 1.25, 1.75, 2.25 -> rows 7, 12, 17, 22
  EXPECT_NEAR(obs1.pressure->p_rel_pa(2, 0), 1.0, 1e-9);
  EXPECT_NEAR(obs1.pressure->p_rel_pa(2, 1), 62.0, 1e-9);
  EXPECT_NEAR(obs1.pressure->p_rel_pa(2, 2), 87.0, 1e-9);
  EXPECT_NEAR(obs1.pressure->p_rel_pa(2, 3), 112.0, 1e-9);

  // A window reaching before the first sample, or the default 64 x 0.5 s: absent.
  o.pressure_window_samples = 6;
  EXPECT_FALSE(c0.observation(0, o).pressure.has_value());
  EXPECT_FALSE(c0.observation(0, ObservationOptions{}).pressure.has_value());
  // No baseline in c2: absent.
  o.pressure_window_samples = 1;
  EXPECT_FALSE(open("c2").observation(1, o).pressure.has_value());
}

TEST_F(CaseReaderTest, ModalitiesCanBeLeftOut) {
  const CaseReader c0 = open("c0");
  ObservationOptions o;
  o.pressure_window_samples = 2;
  const Observation all = c0.observation(1, o);
  EXPECT_EQ(all.available(), Modalities::all());
  ASSERT_TRUE(all.stereo.has_value());
  EXPECT_EQ(cv::norm(all.stereo->left, synthetic_image(1, true), cv::NORM_INF), 0.0);
  o.acoustic = false;
  o.camera = false;
  EXPECT_EQ(c0.observation(1, o).available(), Modalities(Modality::kPressure));
  o.pressure = false;
  o.acoustic = true;
  EXPECT_EQ(c0.observation(1, o).available(), Modalities(Modality::kAcoustic));
  EXPECT_THROW(c0.observation(3, o), DataError);
}

TEST_F(CaseReaderTest, TruthIsInterpolatedForAMovingLeader) {
  const CaseReader c1 = open("c1");
  const GroundTruth a = c1.truth_at(1.0);
  EXPECT_NEAR(a.x_m, 1.1, 1e-12);
  EXPECT_NEAR(a.y_m, 1.2, 1e-12);
  EXPECT_NEAR(a.heading_rad, 0.1, 1e-12);
  EXPECT_EQ(a.direction, Direction::kStraight);  // of the row at or before
  const GroundTruth b = c1.truth_at(2.5);
  EXPECT_NEAR(b.x_m, 1.25, 1e-12);
  EXPECT_NEAR(b.y_m, 1.5, 1e-12);
  EXPECT_NEAR(b.heading_rad, 0.25, 1e-12);
  EXPECT_EQ(b.direction, Direction::kLeft);
  EXPECT_EQ(c1.truth_at(-1.0).x_m, 1.0);
  EXPECT_EQ(c1.truth_at(9.0).y_m, 1.6);
  // Static leader: the case truth at any time.
  const GroundTruth s = open("c0").truth_at(2.0);
  EXPECT_EQ(s.x_m, 0.4);
  EXPECT_EQ(s.direction, Direction::kLeft);
}

TEST_F(CaseReaderTest, BrokenCaseThrowsNamingFileAndLine) {
  auto lines = read_lines(tmp_.sub("cases/c0/acoustic.csv"));
  lines[5] = "0.2,1,oops";
  write_lines(tmp_.sub("cases/c0/acoustic.csv"), lines);
  try {
    open("c0");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("cases/c0/acoustic.csv:6"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DatasetReader(tmp_.str()).open_case("nope"), DataError);
}

}  // namespace
}  // namespace trifuse::data
