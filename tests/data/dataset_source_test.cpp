// DatasetSource: streams the chosen frames of the chosen cases with their truth.
#include "trifuse/data/dataset_source.hpp"

#include "data/test_dataset.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse::data {
namespace {

using namespace trifuse::data::testing;

TEST(DatasetSource, VisitsEveryFrameWithTruth) {
  TempDir tmp;
  write_small_dataset(tmp.str(), ImageFormat::kPng);
  const DatasetSource src(DatasetReader(tmp.str()));
  EXPECT_EQ(src.size(), 7u);
  std::vector<std::string> seen;
  std::vector<double> xs;
  src.for_each([&](const Observation& obs, const GroundTruth& truth) {
    seen.push_back(obs.source + "@" + std::to_string(obs.t_s));
    xs.push_back(truth.x_m);
    EXPECT_TRUE(obs.stereo.has_value());
  });
  ASSERT_EQ(seen.size(), 7u);
  EXPECT_EQ(seen.front(), "c0@2.000000");
  EXPECT_EQ(seen[3], "c1@2.000000");
  EXPECT_EQ(seen.back(), "c2@1.000000");
  EXPECT_DOUBLE_EQ(xs[0], 0.4);
  EXPECT_DOUBLE_EQ(xs[3], 1.2);  // c1 at 2.0 s: the truth series
  EXPECT_DOUBLE_EQ(xs[4], 1.3);  // c1 at 3.0 s
  EXPECT_DOUBLE_EQ(xs[6], 1.6);
}

TEST(DatasetSource, ChosenCasesAndFrames) {
  TempDir tmp;
  write_small_dataset(tmp.str(), ImageFormat::kPng);
  ObservationOptions o;
  o.load_images = false;
  const DatasetSource src(DatasetReader(tmp.str()), {"c2", "c0"}, {{1}, {2, 0}}, o);
  EXPECT_EQ(src.size(), 3u);
  std::vector<double> times;
  src.for_each([&](const Observation& obs, const GroundTruth&) {
    times.push_back(obs.t_s);
    EXPECT_FALSE(obs.stereo.has_value());
  });
  EXPECT_EQ(times, (std::vector<double>{1.0, 2.5, 2.0}));
  EXPECT_THROW(DatasetSource(DatasetReader(tmp.str()), {"c0"}, {{3}}), DataError);
  EXPECT_THROW(DatasetSource(DatasetReader(tmp.str()), {"zz"}), DataError);
  o.pressure_window_samples = 0;
  EXPECT_THROW(DatasetSource(DatasetReader(tmp.str()), o), ConfigError);
}

}  // namespace
}  // namespace trifuse::data
