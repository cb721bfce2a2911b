// `trifuse bench` as a user runs it: exit codes, messages naming file and key, the output files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "eval_fixtures.hpp"

namespace trifuse::eval {
namespace {

struct CliRun {
  int code = -1;
  std::string out;
};

CliRun run_cli(const std::string& args) {
  CliRun r;
  const std::string cmd = std::string(TRIFUSE_CLI_PATH) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(BenchCli, UnknownKeyFailsNamingFileLineAndKey) {
  testing::TempDir tmp;
  testing::write_text(tmp.sub("e.yaml"), "name: e\ndatasets:\n  d: {dir: x}\nprotocols: [{type: paper}]\n"
                                         "estimators: [{type: acoustic_trilateration}]\nthreds: 2\n");
  const CliRun r = run_cli("bench " + tmp.sub("e.yaml") + " --out " + tmp.sub("out"));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("e.yaml:6"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("threds"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(tmp.sub("out")));
}

TEST(BenchCli, BadOverrideIsNamed) {
  const CliRun r = run_cli(std::string("bench ") + TRIFUSE_SOURCE_DIR + "/configs/experiments/geometric.yaml --set protocols[0].split=blockd --print-config");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("--set protocols[0].split=blockd"), std::string::npos) << r.out;
}

TEST(BenchCli, RunsAnExperimentAndWritesItsFiles) {
  TRIFUSE_SKIP_WITHOUT_GEOMETRY();
  testing::TempDir tmp;
  testing::write_text(tmp.sub("e.yaml"), "name: e\ndatasets:\n  d: {dir: " + testing::small_dataset_dir() +
                                             "}\nprotocols: [{type: paper}]\nestimators: [{type: acoustic_trilateration}]\n");
  const CliRun r = run_cli("bench " + tmp.sub("e.yaml") + " --out " + tmp.sub("out") + " -j 2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("protocol paper"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("acoustic_trilateration"), std::string::npos) << r.out;
  for (const char* f : {"metrics.json", "predictions.csv", "run.yaml"})
    EXPECT_TRUE(std::filesystem::exists(tmp.sub(std::string("out/") + f))) << f;
}

TEST(EstimateCli, PrintsEveryEstimateOfTheNamedCaseBesideTheTruth) {
  TRIFUSE_SKIP_WITHOUT_GEOMETRY();
  testing::TempDir tmp;
  testing::write_text(tmp.sub("e.yaml"), "name: e\ndatasets:\n  d: {dir: " + testing::small_dataset_dir() +
                                             "}\nprotocols: [{type: paper}, {type: unseen_locations}]\n"
                                             "estimators: [{type: stereo_triangulation}, {type: acoustic_trilateration}]\n");
  const CliRun r = run_cli("estimate " + tmp.sub("e.yaml") + " -e acoustic_trilateration -p unseen_locations "
                           "--case x080_y070_S --csv " + tmp.sub("est.csv") + " -j 1");
  ASSERT_EQ(r.code, 0) << r.out;
  // unseen_locations tests every frame (4) of a held-out case.
  std::size_t rows = 0;
  for (auto at = r.out.find("\nx080_y070_S "); at != std::string::npos; at = r.out.find("\nx080_y070_S ", at + 1)) ++rows;
  EXPECT_EQ(rows, 4u) << r.out;
  EXPECT_NE(r.out.find("error_m"), std::string::npos) << "the table's header\n" << r.out;
  EXPECT_NE(r.out.find("acoustic_trilateration on unseen_locations: 4 observation(s)"), std::string::npos) << r.out;
  const std::string csv = testing::read_text(tmp.sub("est.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5) << csv;
  EXPECT_EQ(csv.find("stereo_triangulation"), std::string::npos) << "only the named estimator runs";
}

TEST(EstimateCli, AnUnknownEstimatorOrCaseIsNamed) {
  TRIFUSE_SKIP_WITHOUT_GEOMETRY();
  testing::TempDir tmp;
  testing::write_text(tmp.sub("e.yaml"), "name: e\ndatasets:\n  d: {dir: " + testing::small_dataset_dir() +
                                             "}\nprotocols: [{type: paper}]\nestimators: [{type: acoustic_trilateration}]\n");
  CliRun r = run_cli("estimate " + tmp.sub("e.yaml") + " -e wake_fit");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no estimator named wake_fit (there are: acoustic_trilateration)"), std::string::npos) << r.out;
  r = run_cli("estimate " + tmp.sub("e.yaml") + " --case x100_y310_S");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("case x100_y310_S is in no test split"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace trifuse::eval
