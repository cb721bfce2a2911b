// The training data pipeline: preprocessing once, the cache file, shuffled batches, and the one
// pressure-window definition shared by training and inference.
#include "trifuse/learned/sample_cache.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "trifuse/core/error.hpp"
#include "learned_fixtures.hpp"

namespace trifuse::learned {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using testing::observation;
using testing::small_config;
using testing::source;
using testing::VectorSource;

std::vector<float> slot_of(const SampleCache& c, std::size_t i) {
  const SampleLayout& l = c.layout();
  std::vector<float> img(c.image_floats()), p(l.pressure_values), r(l.range_values), t(3);
  c.copy_to(i, 0, img.data(), p.data(), r.data(), t.data());
  img.insert(img.end(), p.begin(), p.end());
  img.insert(img.end(), r.begin(), r.end());
  img.insert(img.end(), t.begin(), t.end());
  return img;
}

TEST(SampleCache, HoldsWhatTheInferencePreprocessingProduces) {
  const VectorSource src = source(3, 5);
  const SamplePreprocessor pre(small_config(), SensorRig::paper_default());
  const SampleCache cache = SampleCache::build(src, pre, 2);
  ASSERT_EQ(cache.size(), 15u);
  EXPECT_EQ(src.passes, 1);
  EXPECT_EQ(cache.case_ids(), (std::vector<std::string>{"case0", "case1", "case2"}));
  for (std::size_t i = 0; i < cache.size(); ++i) {
    const PreprocessedSample s = pre.preprocess(src.items[i].first);
    const std::vector<float> got = slot_of(cache, i);
    const std::size_t n = 32 * 32;
    std::vector<float> image(4 * n);
    decode_image(pre.layout(), s.rgb.data(), s.heatmap.data(), image.data());
    for (std::size_t k = 0; k < 4 * n; ++k) ASSERT_EQ(got[k], image[k]) << i;
    EXPECT_NEAR(image[5], s.rgb[5] / 255.0, 1e-7);
    EXPECT_NEAR(image[3 * n + 5], s.heatmap[5] / 255.0, 1e-7);
    for (std::size_t k = 0; k < s.pressure.size(); ++k) ASSERT_EQ(got[4 * n + k], s.pressure[k]) << i;
    const std::size_t r0 = 4 * n + s.pressure.size();
    for (std::size_t k = 0; k < s.ranges.size(); ++k) ASSERT_EQ(got[r0 + k], s.ranges[k]) << i;
    EXPECT_FLOAT_EQ(cache.target(i)[0], static_cast<float>(src.items[i].second.x_m / 2.0));
    EXPECT_EQ(cache.case_of(i), i / 5);
  }
  const std::vector<float> one = slot_of(SampleCache::build(src, pre, 1), 7), two = slot_of(cache, 7);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k) ASSERT_EQ(one[k], two[k]) << k;  // workers change nothing
}

TEST(SamplePreprocessor, WithRangeConsensusAPingThePreviousOnesOutvoteIsNotRead) {
  const SensorRig rig = SensorRig::paper_default();
  const SamplePreprocessor latest(small_config(), rig), agreed(small_config(), rig, true);
  Observation obs;
  RangeReadings r;
  r.range_m = Eigen::Vector4d(0.30, 1.40, kNaN, 3.50);  // ranger 0's latest: a spurious short echo
  r.age_s = Eigen::Vector4d::Constant(0.05);
  r.previous_range_m = Eigen::MatrixXd(4, 2);
  r.previous_range_m << 1.41, 1.42, 1.40, 1.39, kNaN, kNaN, 3.50, 3.51;
  r.previous_age_s = Eigen::MatrixXd::Constant(4, 2, 0.15);
  obs.ranges = r;
  EXPECT_DOUBLE_EQ(latest.measured_ranges(obs)[0], 0.30);
  const Eigen::VectorXd m = agreed.measured_ranges(obs);
  EXPECT_DOUBLE_EQ(m[0], 0.5 * (1.41 + 1.42));
  EXPECT_DOUBLE_EQ(m[1], 1.40);
  EXPECT_TRUE(std::isnan(m[2]));
  EXPECT_DOUBLE_EQ(m[3], 3.50);
  // Malformed previous pings: the latest ones.
  obs.ranges->previous_range_m.resize(3, 2);
  EXPECT_DOUBLE_EQ(agreed.measured_ranges(obs)[0], 0.30);
  // The preprocessing differs, so do the sample caches' keys; off, the key is what it was.
  EXPECT_NE(SampleCache::key("quick@abc", latest), SampleCache::key("quick@abc", agreed));
  EXPECT_EQ(latest.preprocessing_id().find("range_consensus"), std::string::npos);
}

TEST(SampleCache, FileIsReusedByKeyAndRejectedForOtherPreprocessing) {
  const VectorSource src = source(2, 3);
  const SamplePreprocessor pre(small_config(), SensorRig::paper_default());
  const auto dir = std::filesystem::temp_directory_path() / ("trifuse_cache_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const SampleCache a = SampleCache::open_or_build(dir.string(), "quick@abc", src, pre, 2);
  const SampleCache b = SampleCache::open_or_build(dir.string(), "quick@abc", src, pre, 2);
  EXPECT_EQ(src.passes, 1);  // the second open read the file
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(slot_of(a, i), slot_of(b, i));
  EXPECT_NE(SampleCache::key("quick@abc", pre), SampleCache::key("quick@abd", pre));
  NetworkConfig other = small_config();
  other.oafm.gamma_u = 3.0;
  EXPECT_NE(SampleCache::key("quick@abc", pre), SampleCache::key("quick@abc", SamplePreprocessor(other, SensorRig::paper_default())));
  const std::string path = (dir / ("samples_" + SampleCache::key("quick@abc", pre) + ".bin")).string();
  EXPECT_TRUE(SampleCache::load(path, SampleCache::key("quick@abc", pre), pre.layout()).has_value());
  EXPECT_FALSE(SampleCache::load(path, "0000000000000000", pre.layout()).has_value());
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);  // truncated
  EXPECT_FALSE(SampleCache::load(path, SampleCache::key("quick@abc", pre), pre.layout()).has_value());
  std::filesystem::remove_all(dir);
}

TEST(SampleCache, PaperGaussianDrawsEachCasesRangesFromItsStatistics) {
  const VectorSource src = source(2, 40);
  NetworkConfig cfg = small_config();
  cfg.oafm.acoustic_sampling = AcousticSampling::kPaperGaussian;
  const SamplePreprocessor pre(cfg, SensorRig::paper_default());
  const SampleCache cache = SampleCache::build(src, pre, 2);
  double sum = 0;
  int differ = 0;
  for (std::size_t i = 0; i < 40; ++i) {
    const auto r = cache.ranges_used(i);
    EXPECT_TRUE(std::isnan(r[0]));  // ranger 0 never sees the target
    sum += r[2];
    differ += std::abs(r[2] - src.items[i].first.ranges->range_m[2]) > 1e-6;
  }
  EXPECT_NEAR(sum / 40, 1.0, 0.01);  // case 0's readings: 1.0 +- 0.01
  EXPECT_GT(differ, 35);             // drawn, not the measured readings
  const auto again = SampleCache::build(src, pre, 1).ranges_used(3), first = cache.ranges_used(3);
  EXPECT_TRUE(std::isnan(again[0]));
  for (std::size_t j = 1; j < 4; ++j) EXPECT_EQ(again[j], first[j]);
}

TEST(SampleCache, MissingModalityNamesTheSample) {
  VectorSource src = source(1, 2);
  src.items[1].first.pressure.reset();
  const SamplePreprocessor pre(small_config(), SensorRig::paper_default());
  try {
    SampleCache::build(src, pre, 2);
    FAIL() << "expected a ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("case0: no pressure window"), std::string::npos) << e.what();
  }
}

TEST(BatchLoader, EveryEpochVisitsEverySampleOnceInASeededOrder) {
  const VectorSource src = source(3, 6);
  const SamplePreprocessor pre(small_config(), SensorRig::paper_default());
  const SampleCache cache = SampleCache::build(src, pre, 2);
  std::vector<std::vector<std::size_t>> orders;
  for (int workers : {0, 1, 3}) {
    BatchLoader loader(cache, 4, true, 11, workers);
    EXPECT_EQ(loader.batches_per_epoch(), 5u);  // 18 = 4 x 4 + 2
    loader.start_epoch(2);
    std::vector<std::size_t> seen;
    BatchBuffers b;
    while (loader.next(b)) {
      EXPECT_LE(b.size, 4u);
      for (std::size_t s = 0; s < b.size; ++s) {
        seen.push_back(b.indices[s]);
        EXPECT_FLOAT_EQ(b.target[3 * s + 1], cache.target(b.indices[s])[1]);
        EXPECT_EQ(b.pressure[s * cache.layout().pressure_values + 5],
                  slot_of(cache, b.indices[s])[cache.image_floats() + 5]);
      }
    }
    EXPECT_EQ(std::set<std::size_t>(seen.begin(), seen.end()).size(), 18u);
    orders.push_back(seen);
  }
  EXPECT_EQ(orders[0], orders[1]);
  EXPECT_EQ(orders[0], orders[2]);
  BatchLoader loader(cache, 4, true, 11, 1);
  EXPECT_NE(loader.order(2), loader.order(3));
  EXPECT_EQ(BatchLoader(cache, 4, false, 11, 1).order(5)[17], 17u);
}

// BatchNorm cannot train on a batch of one ("Expected more than 1 value per channel"): a
// shuffled loader drops such a last batch, and its sample falls in another epoch's batches.
// Unshuffled (prediction, eval mode) it is kept.
TEST(BatchLoader, AShuffledLastBatchOfOneIsDropped) {
  const VectorSource src = source(3, 7);
  const SamplePreprocessor pre(small_config(), SensorRig::paper_default());
  const SampleCache cache = SampleCache::build(src, pre, 2);
  BatchLoader shuffled(cache, 4, true, 11, 0);
  EXPECT_EQ(shuffled.batches_per_epoch(), 5u);
  std::set<std::size_t> over_epochs;
  for (int epoch = 0; epoch < 8; ++epoch) {
    shuffled.start_epoch(static_cast<std::uint64_t>(epoch));
    std::size_t seen = 0;
    BatchBuffers b;
    while (shuffled.next(b)) {
      EXPECT_GE(b.size, 2u);
      seen += b.size;
      over_epochs.insert(b.indices.begin(), b.indices.begin() + static_cast<std::ptrdiff_t>(b.size));
    }
    EXPECT_EQ(seen, 20u);
  }
  EXPECT_EQ(over_epochs.size(), 21u);
  EXPECT_EQ(BatchLoader(cache, 4, false, 11, 0).batches_per_epoch(), 6u);
  EXPECT_EQ(BatchLoader(cache, 1, true, 11, 0).batches_per_epoch(), 21u);
}

PressureWindow ramp(int cols, double period) {
  PressureWindow w;
  w.p_rel_pa = Eigen::MatrixXd(9, cols);
  for (int r = 0; r < 9; ++r)
    for (int c = 0; c < cols; ++c) w.p_rel_pa(r, c) = 100.0 * r + c;
  w.period_s = period;
  return w;
}

TEST(PressureWindowSpec, DecimationAndAveragingFromOneDefinition) {
  InputConfig in;  // 64 columns every 0.5 s, divided by 100 Pa
  const PressureWindowSpec dec(in, 10.0);
  EXPECT_EQ(dec.request().samples, 64);
  EXPECT_DOUBLE_EQ(dec.request().period_s, 0.5);
  std::vector<float> a(9 * 64), b(9 * 64);
  dec.reduce(ramp(64, 0.5), a.data());
  EXPECT_FLOAT_EQ(a[2 * 64 + 63], 2.63f);
  dec.reduce(ramp(320, 0.1), b.data());  // a finer window: every fifth column, ending at the last
  EXPECT_FLOAT_EQ(b[2 * 64 + 63], 2.0f + 3.19f);
  EXPECT_FLOAT_EQ(b[2 * 64 + 62], 2.0f + 3.14f);

  in.pressure_reduction = PressureReduction::kAverage;
  const PressureWindowSpec avg(in, 10.0);
  EXPECT_EQ(avg.request().samples, 320);
  EXPECT_DOUBLE_EQ(avg.request().period_s, 0.1);
  avg.reduce(ramp(320, 0.1), b.data());
  EXPECT_FLOAT_EQ(b[2 * 64 + 63], 2.0f + 3.17f);  // mean of columns 315..319
  try {
    avg.reduce(ramp(64, 0.5), b.data());  // already decimated: averaging it would be silent decimation
    FAIL() << "expected a ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("expects 9 ports x 320 columns every 0.1 s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("got 9 ports x 64 columns every 0.5 s"), std::string::npos) << e.what();
  }
  EXPECT_THROW(dec.reduce(ramp(63, 0.5), a.data()), ModelError);
  in.pressure_period_s = 0.25;
  EXPECT_THROW(PressureWindowSpec(in, 10.0), ConfigError);
}

TEST(SamplePreprocessor, RigMismatchIsAConfigError) {
  SensorRig rig = SensorRig::paper_default();
  rig.rangers.pop_back();
  EXPECT_THROW(SamplePreprocessor(small_config(), rig), ConfigError);
}

}  // namespace
}  // namespace trifuse::learned
