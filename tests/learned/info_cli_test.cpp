// `trifuse info --model` as a user runs it: NETWORK.md's numbers in the JSON, latency with --time.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CliResult run_cli(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("trifuse_info_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cmd = std::string("'") + TRIFUSE_CLI_PATH + "' " + args + " > '" + (dir / "out").string() +
                          "' 2> '" + (dir / "err").string() + "'";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(dir / "out");
  r.err = read_text(dir / "err");
  fs::remove_all(dir);
  return r;
}

const std::string kTrimodal = std::string("'") + TRIFUSE_SOURCE_DIR + "/configs/models/trimodal.yaml'";

TEST(InfoCli, JsonReportsNetworkMdCountsPerModule) {
  const CliResult r = run_cli("info --model " + kTrimodal + " --input 224 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("params").get<long>(), 1733083);
  EXPECT_EQ(j.at("macs").get<long>(), 92453120);
  EXPECT_EQ(j.at("flops_ptflops_style").get<long>(), 98155751);
  EXPECT_EQ(j.at("modules").at("oafem").at("macs").get<long>(), 70344576);
  EXPECT_EQ(j.at("modules").at("pfem").at("params").get<long>(), 345632);
  EXPECT_EQ(j.at("modules").at("oapfem").at("params").get<long>(), 164995);
  EXPECT_EQ(j.at("submodules").at("pfem.bilstm").at("macs").get<long>(), 16777216);
  EXPECT_FALSE(j.contains("latency_ms_median"));  // only with --time
}

TEST(InfoCli, TimeAddsTheMedianLatencyAndTableIsReadable) {
  const CliResult r = run_cli("info --model " + kTrimodal + " --input 112 --json --time --threads 1 --runs 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("macs").get<long>(), 41421536);
  EXPECT_GT(j.at("latency_ms_median").get<double>(), 0.0);
  EXPECT_EQ(j.at("threads").get<int>(), 1);
  const CliResult table = run_cli("info --model " + kTrimodal + " --input 224");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("1,733,083"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("92,453,120"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("oafem.stage4"), std::string::npos) << table.out;
}

TEST(InfoCli, InvalidModelConfigNamesEveryProblem) {
  const CliResult r = run_cli("info --model " + kTrimodal + " --set oafem.stem_channels=0 --set head.dropout=2");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("oafem.stem_channels"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("head.dropout"), std::string::npos) << r.err;
}

}  // namespace
