// The network's structure: NETWORK.md's parameter and MAC counts, and every variant's forward pass.
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "learned/network.hpp"
#include "trifuse/learned/network_summary.hpp"

namespace trifuse::learned {
namespace {

const std::string kModels = std::string(TRIFUSE_SOURCE_DIR) + "/configs/models/";

std::map<std::string, ModuleCost> by_name(const NetworkSummary& s) {
  std::map<std::string, ModuleCost> m;
  for (const auto& c : s.modules) m[c.module] = c;
  for (const auto& c : s.submodules) m[c.module] = c;
  m["total"] = s.total;
  return m;
}

TEST(Network, TrimodalReproducesNetworkMdCountsAt224) {
  NetworkConfig cfg = NetworkConfig::load(kModels + "trimodal.yaml");
  cfg.input.size_px = 224;
  const auto m = by_name(summarize_network(cfg));
  EXPECT_EQ(m.at("total").params, 1733083);
  EXPECT_EQ(m.at("total").macs, 92453120);
  EXPECT_EQ(m.at("total").flops_ptflops_style, 98155751);
  EXPECT_EQ(m.at("oafem").params, 1222456);
  EXPECT_EQ(m.at("oafem").macs, 70344576);
  EXPECT_EQ(m.at("pfem").params, 345632);
  EXPECT_EQ(m.at("pfem").macs, 21944320);
  EXPECT_EQ(m.at("pfem.bilstm").params, 264192);
  EXPECT_EQ(m.at("pfem.bilstm").macs, 16777216);
  EXPECT_EQ(m.at("oapfem").params, 164995);
  EXPECT_EQ(m.at("oapfem").macs, 164224);
  // The modules add up to the whole.
  std::int64_t params = 0, macs = 0;
  for (const char* name : {"oafem", "pfem", "oapfem"}) {
    params += m.at(name).params;
    macs += m.at(name).macs;
  }
  EXPECT_EQ(params, m.at("total").params);
  EXPECT_EQ(macs, m.at("total").macs);
}

TEST(Network, EveryCostIsAttributedToASubmodule) {
  for (const char* file : {"trimodal", "baseline1", "baseline2"}) {
    NetworkConfig cfg = NetworkConfig::load(kModels + file + ".yaml");
    cfg.input.size_px = 64;
    const NetworkSummary s = summarize_network(cfg);
    for (const auto& m : s.modules) {
      ModuleCost sum;
      for (const auto& sub : s.submodules)
        if (sub.module.rfind(m.module + ".", 0) == 0) {
          sum.params += sub.params;
          sum.macs += sub.macs;
          sum.flops_ptflops_style += sub.flops_ptflops_style;
        }
      if (m.module == "late_combination") continue;  // a parameter of its own, no children
      EXPECT_EQ(sum.params, m.params) << file << " " << m.module;
      EXPECT_EQ(sum.macs, m.macs) << file << " " << m.module;
      EXPECT_EQ(sum.flops_ptflops_style, m.flops_ptflops_style) << file << " " << m.module;
    }
  }
}

TEST(Network, TrimodalReproducesNetworkMdCountsAt112) {
  NetworkConfig cfg = NetworkConfig::load(kModels + "trimodal.yaml");
  cfg.input.size_px = 112;
  const NetworkSummary s = summarize_network(cfg);
  EXPECT_EQ(s.total.params, 1733083);
  EXPECT_EQ(s.total.macs, 41421536);
  EXPECT_EQ(s.total.flops_ptflops_style, 43155479);
}

TEST(Network, WidthsAreConfigKeys) {
  NetworkConfig cfg;
  cfg.input.size_px = 64;
  const std::int64_t base = summarize_network(cfg).total.params;
  cfg.pfem.lstm_hidden = 64;  // BiLSTM 2 x 4 x 64 (128 + 64 + 2) fewer params, head input 128 smaller
  const std::int64_t smaller = summarize_network(cfg).total.params;
  EXPECT_LT(smaller, base);
  cfg.oafem.end_block = true;
  EXPECT_GT(summarize_network(cfg).total.params, smaller);
}

TEST(Network, EveryVariantRunsABatchOfTwoToThreeStatesInZeroOne) {
  for (const char* file : {"trimodal", "optical", "optical_acoustic", "pressure", "baseline1", "baseline2",
                           "trimodal_ranges"}) {
    NetworkConfig cfg = NetworkConfig::load(kModels + file + ".yaml");
    cfg.input.size_px = 64;
    TrimodalNet net(cfg);
    for (const bool train : {true, false}) {
      net->train(train);
      torch::NoGradGuard no_grad;
      const torch::Tensor y = net->forward(random_batch(cfg, 2, 5));
      ASSERT_EQ(y.dim(), 2) << file;
      EXPECT_EQ(y.size(0), 2) << file;
      EXPECT_EQ(y.size(1), 3) << file;
      EXPECT_GE(y.min().item<float>(), 0.0f) << file;
      EXPECT_LE(y.max().item<float>(), 1.0f) << file;
    }
  }
}

TEST(Network, VariantsHaveTheirBranches) {
  auto names = [](const char* file) {
    NetworkConfig cfg = NetworkConfig::load(kModels + file + ".yaml");
    cfg.input.size_px = 64;
    return TrimodalNet(cfg)->module_names();
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(names("trimodal"), (V{"oafem", "pfem", "oapfem"}));
  EXPECT_EQ(names("optical"), (V{"oafem", "oapfem"}));
  EXPECT_EQ(names("pressure"), (V{"pfem", "oapfem"}));
  EXPECT_EQ(names("baseline2"), (V{"oafem", "pfem", "oafem_head", "pfem_head", "late_combination"}));
}

TEST(Network, EvalModeOutputOfASampleAloneEqualsItsOutputInABatch) {
  NetworkConfig cfg;
  cfg.input.size_px = 64;
  TrimodalNet net(cfg);
  net->eval();
  torch::NoGradGuard no_grad;
  const NetworkBatch batch = random_batch(cfg, 3, 9);
  const torch::Tensor all = net->forward(batch);
  const NetworkBatch one{batch.image.narrow(0, 1, 1), batch.pressure.narrow(0, 1, 1), {}};
  EXPECT_TRUE(torch::allclose(net->forward(one), all.narrow(0, 1, 1), 1e-5, 1e-6));
}

TEST(Network, WrongInputsAreAModelError) {
  NetworkConfig cfg;
  cfg.input.size_px = 64;
  TrimodalNet net(cfg);
  net->eval();
  NetworkBatch b = random_batch(cfg, 1, 1);
  b.image = torch::rand({1, 3, 64, 64});  // RGB where RGBA is expected
  EXPECT_THROW(net->forward(b), ModelError);
  b = random_batch(cfg, 1, 1);
  b.pressure = torch::Tensor();
  EXPECT_THROW(net->forward(b), ModelError);
}

}  // namespace
}  // namespace trifuse::learned
