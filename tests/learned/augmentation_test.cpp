// Augmentation of the ranges behind the heatmap: spurious echoes and dropped readings rebuild the
// heatmap and the range features through the same OAFM as inference; the image is untouched.
#include <gtest/gtest.h>

#include <algorithm>

#include "learned/augmentation.hpp"
#include "learned_fixtures.hpp"

namespace trifuse::learned {
namespace {

struct Fixture {
  NetworkConfig cfg = testing::small_config();  // heatmap_and_ranges: the range features are visible
  SamplePreprocessor pre{cfg, SensorRig::paper_default()};
  testing::VectorSource src = testing::source(2, 4);
  SampleCache cache = SampleCache::build(src, pre, 1);

  BatchBuffers first_batch() const {
    BatchLoader loader(cache, cache.size(), false, 1, 1);
    loader.start_epoch(0);
    BatchBuffers b;
    EXPECT_TRUE(loader.next(b));
    return b;
  }
};

// Range features of slot s: the 4 ranges over range_scale_m (0 when filtered out), then 4 masks.
std::vector<float> features(const BatchBuffers& b, const SampleLayout& l, std::size_t s) {
  return {b.ranges.begin() + static_cast<std::ptrdiff_t>(s * l.range_values),
          b.ranges.begin() + static_cast<std::ptrdiff_t>((s + 1) * l.range_values)};
}

TEST(Augmentation, SpuriousEchoesReplaceEveryReadingWithinTheFilterWhenCertain) {
  Fixture f;
  const SampleLayout& l = f.cache.layout();
  ASSERT_EQ(l.range_values, 8u);
  const BatchBuffers clean = f.first_batch();
  BatchBuffers b = clean;
  AugmentOptions o;
  o.range_outlier_probability = 1.0;
  augment_batch(b, f.cache, f.pre, o, 7);
  const double scale = f.cfg.input.range_scale_m;
  for (std::size_t s = 0; s < b.size; ++s) {
    const auto before = features(clean, l, s), after = features(b, l, s);
    EXPECT_EQ(before[4], 0.0f) << "ranger 0 of the fixture has no echo";
    for (std::size_t j = 0; j < 4; ++j) {
      EXPECT_EQ(after[4 + j], 1.0f) << "a spurious echo is a reading, slot " << s << " ranger " << j;
      EXPECT_GE(after[j] * scale, f.cfg.oafm.lower_m - 1e-6);
      EXPECT_LE(after[j] * scale, f.cfg.oafm.upper_m + 1e-6);
      EXPECT_NE(after[j], before[j]);
    }
  }
  // The heatmap follows the new ranges; the image does not move.
  const std::size_t per = f.cache.image_floats();
  EXPECT_TRUE(std::equal(b.image.begin(), b.image.begin() + static_cast<std::ptrdiff_t>(l.rgb_bytes), clean.image.begin()));
  EXPECT_FALSE(std::equal(b.image.begin() + static_cast<std::ptrdiff_t>(l.rgb_bytes),
                          b.image.begin() + static_cast<std::ptrdiff_t>(per), clean.image.begin() + static_cast<std::ptrdiff_t>(l.rgb_bytes)));
}

TEST(Augmentation, DroppedReadingsLeaveNoEchoAndAnEmptyHeatmap) {
  Fixture f;
  const SampleLayout& l = f.cache.layout();
  BatchBuffers b = f.first_batch();
  AugmentOptions o;
  o.range_dropout_probability = 1.0;
  augment_batch(b, f.cache, f.pre, o, 7);
  for (std::size_t s = 0; s < b.size; ++s) {
    for (float v : features(b, l, s)) EXPECT_EQ(v, 0.0f);
    const float* h = b.image.data() + s * f.cache.image_floats() + l.rgb_bytes;
    EXPECT_EQ(*std::max_element(h, h + l.heatmap_bytes), 0.0f) << "J = 0: no attention anywhere";
  }
}

TEST(Augmentation, TheRangesStayAsTheyWereWhenOnlyTheImageIsAugmented) {
  Fixture f;
  const BatchBuffers clean = f.first_batch();
  BatchBuffers b = clean;
  AugmentOptions o;
  o.brightness = 0.3;
  ASSERT_FALSE(o.ranges());
  augment_batch(b, f.cache, f.pre, o, 7);
  EXPECT_EQ(b.ranges, clean.ranges);
}

TEST(Augmentation, ProbabilitiesOutsideTheUnitIntervalAreNamed) {
  TrainOptions o;
  o.augment.range_outlier_probability = 1.5;
  o.augment.range_dropout_probability = -0.1;
  std::string all;
  for (const auto& p : o.validate()) all += p.to_string() + "\n";
  EXPECT_NE(all.find("augment.range_outlier_probability"), std::string::npos) << all;
  EXPECT_NE(all.find("augment.range_dropout_probability"), std::string::npos) << all;
}

}  // namespace
}  // namespace trifuse::learned
