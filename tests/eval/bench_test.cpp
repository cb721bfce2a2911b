// The harness end to end on a small simulated dataset with a simple registered estimator.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "eval_fixtures.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/eval/bench.hpp"

namespace trifuse::eval {
namespace {

ExperimentConfig small_experiment(const std::string& dir) {
  testing::register_test_estimator();
  const std::string yaml = "name: small\nseed: 3\nthreads: 2\ndatasets:\n  small:\n    dir: " + testing::small_dataset_dir() +
                           "\nprotocols:\n  - type: paper\n  - type: unseen_locations\n"
                           "conditions: [all, near, far, rows, \"beams>=3\", in_view]\n"
                           "estimators:\n  - type: test_echo_centroid\n    name: centroid\n"
                           "  - type: test_echo_centroid\n    name: centroid_short\n    max_range_m: 1.0\n";
  testing::write_text(dir + "/exp.yaml", yaml);
  return ExperimentConfig::load(dir + "/exp.yaml");
}

TEST(Bench, RunsEveryEstimatorOnEveryProtocolAndCondition) {
  testing::TempDir tmp;
  const ExperimentConfig cfg = small_experiment(tmp.str());
  const BenchResult r = run_bench(cfg);
  // 18 cases x 4 frames: paper tests 1 frame a case, unseen 6 cases x 4 frames; 2 estimators.
  EXPECT_EQ(r.predictions.size(), 2u * (18u + 24u));
  // Conditions: all, near, far, y070, y190, beams>=3, in_view.
  EXPECT_EQ(r.results.size(), 2u * 2u * 7u);
  ASSERT_EQ(r.fits.size(), 4u);
  EXPECT_EQ(r.fits[0].train_observations, 54u);
  EXPECT_TRUE(r.fits[0].cloned);
  for (const auto& row : r.results) {
    if (row.condition != "all") continue;
    EXPECT_GT(row.n, 0u);
    EXPECT_TRUE(row.crlb_m.has_value()) << "an acoustic-only estimator gets the bound";
  }
  // The short-range variant hears nothing beyond 1 m: invalid on the far row.
  for (const auto& row : r.results)
    if (row.estimator == "centroid_short" && row.condition == "far") EXPECT_DOUBLE_EQ(row.valid_fraction, 0.0);
}

TEST(Bench, WritesTheContractFilesAndTheSameSplitTwice) {
  testing::TempDir tmp;
  const ExperimentConfig cfg = small_experiment(tmp.str());
  const BenchResult a = run_bench(cfg);
  write_bench_outputs(tmp.sub("out"), cfg, a, script_figure_maker(std::string(TRIFUSE_SOURCE_DIR) + "/scripts/bench_figures.py"));
  const auto j = nlohmann::json::parse(testing::read_text(tmp.sub("out/metrics.json")));
  EXPECT_EQ(j["schema"], "trifuse.metrics/1");
  EXPECT_EQ(j["results"].size(), a.results.size());
  const std::string csv = testing::read_text(tmp.sub("out/predictions.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')), kPredictionsHeader);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), a.predictions.size() + 1);
  const std::string run = testing::read_text(tmp.sub("out/run.yaml"));
  for (const char* k : {"git_revision", "libraries:", "machine:", "seed: 3", "fits:"})
    EXPECT_NE(run.find(k), std::string::npos) << k;
  EXPECT_FALSE(std::filesystem::exists(tmp.sub("out.partial")));
  // The figures and the report that links them.
  for (const char* f : {"scatter_paper.png", "violin_d_paper.png", "confusion_paper.png", "error_vs_range_unseen_locations.png"})
    EXPECT_GT(std::filesystem::file_size(tmp.sub(std::string("out/figures/") + f)), 1000u) << f;
  const std::string report = testing::read_text(tmp.sub("out/report.md"));
  for (const char* k : {"## What was run", "## The answer", "Under `paper`", "## Comparison", "Statistical results",
                        "Turn Left", "figures/scatter_paper.png"})
    EXPECT_NE(report.find(k), std::string::npos) << k;
  // Same config and seed: the same predictions (latency aside, which is a measurement).
  const BenchResult b = run_bench(cfg);
  ASSERT_EQ(a.predictions.size(), b.predictions.size());
  for (std::size_t i = 0; i < a.predictions.size(); ++i) {
    Prediction pa = a.predictions[i], pb = b.predictions[i];
    pa.estimate.timings.total_ms = pb.estimate.timings.total_ms = 0.0;
    EXPECT_EQ(prediction_csv_row(pa), prediction_csv_row(pb));
  }
  // A second write replaces the first only once complete.
  write_bench_outputs(tmp.sub("out"), cfg, b);
  EXPECT_TRUE(std::filesystem::exists(tmp.sub("out/metrics.json")));
  EXPECT_FALSE(std::filesystem::exists(tmp.sub("out.old")));
}

// A pipeline's member configured like a listed estimator takes that estimator's estimates
// instead of computing them again: the same predictions as without sharing, and the member's
// time is still in the pipeline's latency.
TEST(Bench, PipelineMembersRecallTheListedEstimatorsEstimates) {
  testing::TempDir tmp;
  testing::register_test_estimator();
  auto experiment = [&](bool share) {
    const std::string yaml =
        "name: shared\nseed: 3\nthreads: 2\ndatasets:\n  small:\n    dir: " + testing::small_dataset_dir() +
        "\nprotocols:\n  - type: paper\nconditions: [all]\neval: {share_member_estimates: " + (share ? "true" : "false") +
        "}\nestimators:\n  - type: test_echo_centroid\n    name: centroid\n"
        "  - type: covariance_weighted\n    name: fused\n"
        "    members: [{type: test_echo_centroid, name: centroid}, {type: test_echo_centroid, name: short, max_range_m: 1.0}]\n";
    testing::write_text(tmp.str() + "/exp.yaml", yaml);
    return run_bench(ExperimentConfig::load(tmp.str() + "/exp.yaml"));
  };
  const BenchResult shared = experiment(true), alone = experiment(false);
  EXPECT_EQ(shared.recalled_estimates, 18) << "one per test frame: centroid inside the pipeline";
  EXPECT_EQ(alone.recalled_estimates, 0);
  ASSERT_EQ(shared.predictions.size(), alone.predictions.size());
  for (std::size_t i = 0; i < shared.predictions.size(); ++i) {
    Prediction a = shared.predictions[i], b = alone.predictions[i];
    a.estimate.timings = b.estimate.timings = {};
    EXPECT_EQ(prediction_csv_row(a), prediction_csv_row(b)) << i;
  }
  for (const auto& p : shared.predictions)
    if (p.estimator == "fused") EXPECT_GT(p.estimate.timings.recalled_ms, 0.0);
}

// Fits side by side (parallel_fits, each on its share of the threads) give the predictions and
// the fit records, in the protocols' and the list's order, of fits one by one; a pipeline fitted
// beside its member waits for the member's fit instead of fitting it again.
TEST(Bench, FitsSideBySideGiveTheResultsOfOneByOne) {
  testing::TempDir tmp;
  testing::register_test_estimator();
  const std::string yaml =
      "name: side\nseed: 3\nthreads: 2\ndatasets:\n  small:\n    dir: " + testing::small_dataset_dir() +
      "\nprotocols:\n  - type: paper\n  - type: unseen_locations\nconditions: [all, near]\nestimators:\n"
      "  - type: test_echo_centroid\n    name: centroid\n"
      "  - type: covariance_weighted\n    name: fused\n"
      "    members: [{type: test_echo_centroid, name: centroid}, {type: test_echo_centroid, name: short, max_range_m: 1.0}]\n"
      "  - type: test_echo_centroid\n    name: short\n    max_range_m: 1.0\n";
  testing::write_text(tmp.str() + "/exp.yaml", yaml);
  ExperimentConfig cfg = ExperimentConfig::load(tmp.str() + "/exp.yaml");
  cfg.parallel_fits = 1;
  const BenchResult one_by_one = run_bench(cfg);
  cfg.parallel_fits = 2;
  const BenchResult side_by_side = run_bench(cfg);
  ASSERT_EQ(one_by_one.fits.size(), 6u);
  ASSERT_EQ(side_by_side.fits.size(), 6u);
  for (std::size_t i = 0; i < one_by_one.fits.size(); ++i) {
    EXPECT_EQ(side_by_side.fits[i].protocol, one_by_one.fits[i].protocol) << i;
    EXPECT_EQ(side_by_side.fits[i].estimator, one_by_one.fits[i].estimator) << i;
  }
  EXPECT_EQ(side_by_side.fits[0].protocol, "paper");
  EXPECT_EQ(side_by_side.fits[3].protocol, "unseen_locations");
  ASSERT_EQ(one_by_one.predictions.size(), side_by_side.predictions.size());
  for (std::size_t i = 0; i < one_by_one.predictions.size(); ++i) {
    Prediction a = one_by_one.predictions[i], b = side_by_side.predictions[i];
    a.estimate.timings = b.estimate.timings = {};
    EXPECT_EQ(prediction_csv_row(a), prediction_csv_row(b)) << i;
  }
  EXPECT_EQ(side_by_side.recalled_estimates, one_by_one.recalled_estimates);
}

TEST(Bench, ConfigRejectsANegativeParallelFits) {
  testing::TempDir tmp;
  ExperimentConfig cfg = small_experiment(tmp.str());
  cfg.parallel_fits = -1;
  bool named = false;
  for (const auto& p : cfg.validate()) named = named || p.to_string().find("parallel_fits") != std::string::npos;
  EXPECT_TRUE(named);
}

// An experiment file's report.notes reach report.md, after the orderings.
TEST(Bench, TheExperimentFilesNotesAreInTheReport) {
  testing::TempDir tmp;
  ExperimentConfig cfg = small_experiment(tmp.str());
  cfg.report.notes = {"centroid_short is blind beyond 1 m: its far rows are invalid.", "second note"};
  write_bench_outputs(tmp.sub("out"), cfg, run_bench(cfg));
  const std::string report = testing::read_text(tmp.sub("out/report.md"));
  const auto heading = report.find("## Notes from the experiment file");
  ASSERT_NE(heading, std::string::npos);
  EXPECT_NE(report.find("- centroid_short is blind beyond 1 m: its far rows are invalid.\n- second note\n", heading),
            std::string::npos);
}

// A cross-dataset protocol on one dataset must hold locations out, or it would test what it fitted.
TEST(Bench, OneDatasetCrossProtocolMustHoldLocationsOut) {
  testing::TempDir tmp;
  ExperimentConfig cfg = small_experiment(tmp.str());
  ProtocolSpec traj;
  traj.type = "trajectory";
  traj.test_dataset = "small";
  cfg.protocols = {traj};
  std::string all;
  for (const auto& p : cfg.validate()) all += p.to_string() + "\n";
  EXPECT_NE(all.find("protocols[0].test_locations"), std::string::npos) << all;
  cfg.protocols[0].test_locations = "held_out";
  EXPECT_TRUE(cfg.validate().empty());
}

TEST(Bench, BadEstimatorOptionsFailBeforeAnyWork) {
  testing::TempDir tmp;
  ExperimentConfig cfg = small_experiment(tmp.str());
  cfg.estimators[1]["max_range_mm"] = 3;
  try {
    run_bench(cfg);
    FAIL() << "an unknown key must be rejected";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("max_range_mm"), std::string::npos) << e.what();
  }
}

TEST(Bench, ConfigProblemsAreListedTogether) {
  testing::TempDir tmp;
  testing::write_text(tmp.sub("bad.yaml"),
                      "name: bad\ndatasets:\n  a: {simulate: x.yaml, dir: y}\nprotocols:\n  - type: papr\n"
                      "    dataset: nope\nconditions: [nearby]\nestimators: []\n");
  try {
    ExperimentConfig::load(tmp.sub("bad.yaml"));
    FAIL();
  } catch (const ConfigError& e) {
    const std::string all = e.what();
    for (const char* k : {"datasets.a", "protocols[0].type", "protocols[0].dataset", "conditions[0]", "estimators"})
      EXPECT_NE(all.find(k), std::string::npos) << k << " in " << all;
    EXPECT_NE(all.find("bad.yaml:"), std::string::npos);
  }
}

TEST(Bench, NarrowingToOneEstimatorAndProtocolLeavesTheExperimentAsItWas) {
  testing::TempDir tmp;
  const ExperimentConfig cfg = small_experiment(tmp.str());
  const std::size_t i = find_estimator(cfg, "centroid_short");
  EXPECT_EQ(i, 1u);
  const ExperimentConfig one = narrowed(cfg, i, find_protocol(cfg, "unseen_locations"));
  ASSERT_EQ(one.estimators.size(), 1u);
  EXPECT_EQ(estimator_name(one.estimators[0]), "centroid_short");
  ASSERT_EQ(one.protocols.size(), 1u);
  EXPECT_EQ(one.protocols[0].type, "unseen_locations");
  // The original keeps both estimators (yaml-cpp nodes are references: assignment writes through).
  ASSERT_EQ(cfg.estimators.size(), 2u);
  EXPECT_EQ(estimator_name(cfg.estimators[0]), "centroid");
  EXPECT_EQ(find_estimator(cfg, ""), 0u);
  EXPECT_EQ(find_protocol(cfg, "").type, "paper");
  try {
    find_estimator(cfg, "centroyd");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("centroid, centroid_short"), std::string::npos) << e.what();
  }
  EXPECT_THROW(find_protocol(cfg, "paper_blocked"), ConfigError);
}

TEST(Bench, OnlyTheNamedCasesAreTestedAndAnUntestedOneIsAnError) {
  testing::TempDir tmp;
  const ExperimentConfig cfg = small_experiment(tmp.str());
  const BenchResult full = run_bench(cfg);
  ASSERT_FALSE(full.predictions.empty());
  const std::string id = full.predictions.front().case_id;
  BenchOptions o;
  o.only_cases = {id};
  const BenchResult r = run_bench(cfg, o);
  ASSERT_FALSE(r.predictions.empty());
  std::size_t expected = 0;
  for (const auto& p : full.predictions) expected += p.case_id == id;
  EXPECT_EQ(r.predictions.size(), expected);
  for (const auto& p : r.predictions) EXPECT_EQ(p.case_id, id);
  o.only_cases = {id, "x999_y999_S"};
  try {
    run_bench(cfg, o);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("x999_y999_S"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace trifuse::eval
