#include "trifuse/learned/network_config.hpp"

#include <algorithm>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "trifuse/core/error.hpp"

namespace trifuse::learned {
namespace {

const std::string kModels = std::string(TRIFUSE_SOURCE_DIR) + "/configs/models/";

std::vector<std::string> problems_of(const std::string& yaml) {
  try {
    config::load<NetworkConfig>(config::load_string(yaml, "test.yaml"), "test.yaml");
  } catch (const ConfigError& e) {
    return e.problems();
  }
  return {};
}

bool mentions(const std::vector<std::string>& problems, const std::string& text) {
  return std::any_of(problems.begin(), problems.end(),
                     [&](const std::string& p) { return p.find(text) != std::string::npos; });
}

TEST(NetworkConfig, TrimodalYamlIsTheNetworkMdConfigurationAndListsEveryKey) {
  const NetworkConfig file = NetworkConfig::load(kModels + "trimodal.yaml");
  EXPECT_EQ(config::dump(config::to_yaml(file)), config::dump(config::to_yaml(NetworkConfig{})));
  // Every key of the struct appears in the file (the file documents the whole configuration).
  const YAML::Node node = config::load_file(kModels + "trimodal.yaml");
  for (const auto& kv : config::to_yaml(NetworkConfig{}))
    EXPECT_TRUE(node[kv.first.as<std::string>()].IsDefined()) << kv.first.as<std::string>();
}

TEST(NetworkConfig, EveryVariantFileLoads) {
  for (const char* f : {"optical", "optical_acoustic", "pressure", "baseline1", "baseline2", "trimodal_ranges"})
    EXPECT_NO_THROW(NetworkConfig::load(kModels + f + ".yaml")) << f;
  EXPECT_EQ(NetworkConfig::load(kModels + "optical.yaml").image_channels(), 3);
  EXPECT_EQ(NetworkConfig::load(kModels + "trimodal_ranges.yaml").range_features(), 8);
}

TEST(NetworkConfig, ValidationListsEveryProblemAtOnce) {
  const auto problems = problems_of(R"(
input: {size_px: 16, pressure_samples: 1}
modalities: optical
acoustic_features: heatmap_and_ranges
fusion: late
oafm: {gamma_u: 0}
oafem:
  stages:
    - {out_channels: 20, intrinsic_blocks: 0, group_width: 8}
    - {out_channels: 24, intrinsic_blocks: 1, group_width: 1}
pfem: {kernel_size: 4, conv_channels: []}
head: {dropout: 1.0}
)");
  EXPECT_EQ(problems.size(), 11u) << [&] {
    std::string all;
    for (const auto& p : problems) all += p + "\n";
    return all;
  }();
  for (const char* key : {"input.size_px", "input.pressure_samples", "acoustic_features", "fusion", "oafm.gamma_u",
                          "oafem.stages[0].intrinsic_blocks", "oafem.stages[0].group_width",
                          "oafem.stages[1].group_width", "pfem.kernel_size", "pfem.conv_channels", "head.dropout"})
    EXPECT_TRUE(mentions(problems, key)) << key;
  EXPECT_TRUE(mentions(problems, "test.yaml:"));  // located in the file
}

TEST(NetworkConfig, UnknownKeysAndWrongValuesAreRejected) {
  const auto problems = problems_of(R"(
modalitis: optical
oafem: {stem_channel: 16}
pressure_encoder: lstm
head: {dropout: x}
)");
  ASSERT_EQ(problems.size(), 4u);
  EXPECT_TRUE(mentions(problems, "modalitis"));
  EXPECT_TRUE(mentions(problems, "oafem.stem_channel"));
  EXPECT_TRUE(mentions(problems, "cnn_bilstm, cnn"));
  EXPECT_TRUE(mentions(problems, "head.dropout: expected a number"));
}

TEST(NetworkConfig, GhostSplitFollowsTheReference) {
  const OafemConfig o;
  const int expected[4][2] = {{12, 12}, {24, 24}, {48, 48}, {96, 96}};
  for (int i = 0; i < 4; ++i) {
    const GhostSplit s = ghost_split(o.stages[static_cast<std::size_t>(i)], o);
    EXPECT_EQ(s.intrinsic_group_width, 6);
    EXPECT_EQ(s.intrinsic, expected[i][0]);
    EXPECT_EQ(s.cheap, expected[i][1]);
  }
}

}  // namespace
}  // namespace trifuse::learned
