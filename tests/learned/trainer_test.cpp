// The trainer: it learns, it stops on request and resumes bit-identically, eval mode is really on
// (a sample alone equals the same sample inside a batch), and checkpoints name their problems.
#include "learned/trainer.hpp"

#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "learned/checkpoint.hpp"
#include "learned/zip_integrity.hpp"
#include "learned_fixtures.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse::learned {
namespace {

namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("trifuse_trainer_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

TrainOptions tiny_recipe(int epochs) {
  TrainOptions o;
  o.epochs = epochs;
  o.batch_size = 8;
  o.learning_rate = 0.02;
  o.threads = 1;
  o.loader_workers = 1;
  o.augment.brightness = 0.2;
  o.augment.range_jitter_m = 0.02;
  o.augment.pressure_noise_pa = 2.0;
  return o;
}

NetworkConfig tiny_config() {
  NetworkConfig cfg = testing::small_config();
  cfg.head.dropout = 0.2;  // exercises the dropout generator across the resume
  return cfg;
}

struct Fixture {
  NetworkConfig cfg = tiny_config();
  SamplePreprocessor pre{cfg, SensorRig::paper_default()};
  testing::VectorSource src = testing::source(3, 8);
  SampleCache cache = SampleCache::build(src, pre, 1);
  std::vector<std::size_t> train, val;
  Fixture() {
    for (std::size_t i = 0; i < cache.size(); ++i) (i % 6 == 5 ? val : train).push_back(i);
  }
};

void expect_identical(TrimodalNet& a, TrimodalNet& b) {
  auto pa = a->named_parameters(), pb = b->named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (const auto& kv : pa) EXPECT_TRUE(torch::equal(kv.value(), pb[kv.key()])) << kv.key();
  auto ba = a->named_buffers(), bb = b->named_buffers();
  for (const auto& kv : ba) EXPECT_TRUE(torch::equal(kv.value(), bb[kv.key()])) << kv.key();
}

TEST(Trainer, StopDuringAnEpochThenResumeGivesBitIdenticalWeights) {
  Fixture f;
  CheckpointMeta meta;
  TrimodalNet straight = Trainer(f.cfg, tiny_recipe(3), f.pre)
                             .run(f.cache, f.train, f.val, temp_path("straight.pt"), false, "data", {}, meta);
  EXPECT_EQ(meta.epochs_done, 3);

  const std::string ck = temp_path("stopped.pt");
  TrainProgress stop_in_epoch_2;
  int epoch_now = 0;
  stop_in_epoch_2.begin_epoch = [&](int e, int, std::size_t) { epoch_now = e; };
  stop_in_epoch_2.tick = [&](std::size_t, double, double) {
    if (epoch_now == 2) training_stop_flag().store(true);
  };
  EXPECT_THROW(Trainer(f.cfg, tiny_recipe(3), f.pre).run(f.cache, f.train, f.val, ck, false, "data", stop_in_epoch_2, meta),
               TrainingStopped);
  training_stop_flag().store(false);
  EXPECT_EQ(read_checkpoint_meta(ck).epochs_done, 1) << "the stopped epoch is lost, the finished one kept";

  TrimodalNet resumed = Trainer(f.cfg, tiny_recipe(3), f.pre).run(f.cache, f.train, f.val, ck, true, "data", {}, meta);
  EXPECT_EQ(meta.epochs_done, 3);
  expect_identical(straight, resumed);
}

// The harness trains protocols side by side (parallel_fits): two trainings on two threads at
// once, with dropout, end with exactly the weights each gets alone. Neither the initialization
// nor the dropout may draw from a generator the other one shares.
TEST(Trainer, TwoTrainingsSideBySideGiveTheWeightsOfEachAlone) {
  Fixture f;
  TrainOptions other = tiny_recipe(2);
  other.seed = 7;
  auto train = [&](const TrainOptions& o) {
    CheckpointMeta meta;
    return Trainer(f.cfg, o, f.pre).run(f.cache, f.train, f.val, "", false, "data", {}, meta);
  };
  TrimodalNet alone_a = train(tiny_recipe(2)), alone_b = train(other);
  TrimodalNet side_a{nullptr}, side_b{nullptr};
  std::thread t([&] { side_b = train(other); });
  side_a = train(tiny_recipe(2));
  t.join();
  expect_identical(alone_a, side_a);
  expect_identical(alone_b, side_b);
}

TEST(Trainer, ResumeRefusesAnotherRecipeOrOtherData) {
  Fixture f;
  CheckpointMeta meta;
  const std::string ck = temp_path("recipe.pt");
  Trainer(f.cfg, tiny_recipe(1), f.pre).run(f.cache, f.train, f.val, ck, false, "data", {}, meta);
  TrainOptions other = tiny_recipe(2);
  other.learning_rate = 0.5;
  EXPECT_THROW(Trainer(f.cfg, other, f.pre).run(f.cache, f.train, f.val, ck, true, "data", {}, meta), ModelError);
  EXPECT_THROW(Trainer(f.cfg, tiny_recipe(2), f.pre).run(f.cache, f.train, f.val, ck, true, "other", {}, meta), ModelError);
}

TEST(Trainer, TheLossFallsOnALearnableTask) {
  Fixture f;
  TrainOptions o = tiny_recipe(12);
  o.augment = {};
  o.optimizer = OptimizerKind::kAdamW;
  o.learning_rate = 3e-3;
  o.weight_decay = 0.0;
  CheckpointMeta meta;
  std::vector<double> losses;
  TrainProgress p;
  p.end_epoch = [&](const EpochRecord& r) { losses.push_back(r.train_loss); };
  Trainer(f.cfg, o, f.pre).run(f.cache, f.train, f.val, "", false, "data", p, meta);
  ASSERT_EQ(losses.size(), 12u);
  EXPECT_LT(losses.back(), 0.5 * losses.front()) << "first " << losses.front() << ", last " << losses.back();
}

TEST(Trainer, ADivergingRunIsAnErrorNotANetwork) {
  Fixture f;
  TrainOptions o = tiny_recipe(3);
  o.learning_rate = 1e6;
  o.augment = {};
  CheckpointMeta meta;
  try {
    Trainer(f.cfg, o, f.pre).run(f.cache, f.train, f.val, "", false, "data", {}, meta);
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
  }
}

TEST(Trainer, OneCycleWarmsUpThenDecaysAndStepDropsEveryStepEpochs) {
  Fixture f;
  TrainOptions o = tiny_recipe(10);
  o.schedule = LrSchedule::kOneCycle;
  o.learning_rate = 1.0;
  const Trainer one(f.cfg, o, f.pre);
  EXPECT_NEAR(one.learning_rate(0, 0, 10), 1.0 / 25, 1e-12);
  EXPECT_NEAR(one.learning_rate(3, 0, 10), 1.0, 1e-12);  // the end of the 30 % warm-up
  EXPECT_LT(one.learning_rate(9, 9, 10), 1e-3);
  o.schedule = LrSchedule::kStep;
  o.lr_step_epochs = 4;
  const Trainer step(f.cfg, o, f.pre);
  EXPECT_DOUBLE_EQ(step.learning_rate(3, 5, 10), 1.0);
  EXPECT_DOUBLE_EQ(step.learning_rate(4, 0, 10), 0.1);
  EXPECT_NEAR(step.learning_rate(8, 0, 10), 0.01, 1e-15);
}

TEST(TrainedNetwork, ASampleAloneGivesItsOutputInsideABatch) {
  Fixture f;
  CheckpointMeta meta;
  TrimodalNet net = Trainer(f.cfg, tiny_recipe(1), f.pre).run(f.cache, f.train, f.val, "", false, "data", {}, meta);
  std::vector<std::size_t> all(f.cache.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const auto batched = predict_samples(net, f.cache, all, all.size());
  for (std::size_t i : {std::size_t{0}, std::size_t{7}, all.size() - 1}) {
    const auto alone = predict_samples(net, f.cache, {i}, 1);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(alone[0][k], batched[i][k], 1e-5) << "sample " << i << " state " << k;
  }
}

TEST(Checkpoint, AnotherArchitectureIsAnErrorNamingBothAndTheKey) {
  Fixture f;
  CheckpointMeta meta;
  const std::string ck = temp_path("arch.pt");
  Trainer(f.cfg, tiny_recipe(1), f.pre).run(f.cache, f.train, f.val, ck, false, "data", {}, meta);
  NetworkConfig other = f.cfg;
  other.oafem.stem_channels = 8;
  try {
    check_architecture(read_checkpoint_meta(ck), ck, other, "configs/models/other.yaml");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(ck), std::string::npos) << m;
    EXPECT_NE(m.find("configs/models/other.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("oafem.stem_channels"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(check_architecture(read_checkpoint_meta(ck), ck, f.cfg, "same"));
}

TEST(Checkpoint, AnUnwritablePlaceIsAnErrorNamingItAndLeavesNoFile) {
  Fixture f;
  const std::string blocker = temp_path("a_file");
  std::ofstream(blocker) << "not a directory";
  const std::string ck = blocker + "/sub/checkpoint.pt";  // its directory cannot exist
  CheckpointMeta meta;
  try {
    Trainer(f.cfg, tiny_recipe(1), f.pre).run(f.cache, f.train, f.val, ck, false, "data", {}, meta);
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(ck), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(ck));
}

TEST(Checkpoint, ATruncatedFileIsAnErrorNamingIt) {
  Fixture f;
  CheckpointMeta meta;
  const std::string ck = temp_path("whole.pt");
  Trainer(f.cfg, tiny_recipe(1), f.pre).run(f.cache, f.train, f.val, ck, false, "data", {}, meta);
  const std::string cut = temp_path("cut.pt");
  {
    std::ifstream in(ck, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  try {
    read_checkpoint_meta(cut);
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(cut), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_checkpoint_meta(temp_path("absent.pt")), ModelError);
}

// LibTorch does not check a record's CRC-32: a flipped bit in a weight would load as another
// weight. The checkpoint reader checks every record, so it is an error naming the record.
TEST(Checkpoint, AFlippedBitInAWeightIsAnErrorNamingTheRecord) {
  Fixture f;
  CheckpointMeta meta;
  const std::string ck = temp_path("whole.pt");
  Trainer(f.cfg, tiny_recipe(1), f.pre).run(f.cache, f.train, f.val, ck, false, "data", {}, meta);
  std::string bytes;
  {
    std::ifstream in(ck, std::ios::binary);
    bytes.assign((std::istreambuf_iterator<char>(in)), {});
  }
  EXPECT_EQ(zip_integrity_problem(bytes), "");
  // The data of the record archive/data/3: after its local header (30 bytes, name, extra field).
  std::size_t local = bytes.find("archive/data/3");
  ASSERT_NE(local, std::string::npos);
  local -= 30;
  const auto u16 = [&](std::size_t at) { return static_cast<unsigned char>(bytes[at]) | static_cast<unsigned char>(bytes[at + 1]) << 8; };
  const std::size_t data = local + 30 + u16(local + 26) + u16(local + 28);
  bytes[data] = static_cast<char>(bytes[data] ^ 0x01);
  const std::string flipped = temp_path("flipped.pt");
  std::ofstream(flipped, std::ios::binary) << bytes;
  try {
    read_checkpoint_meta(flipped);
    FAIL() << "a corrupted weight loaded";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(flipped), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("archive/data/3 fails its CRC-32 check"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CheckpointFile{flipped}, ModelError) << "the weights cannot be reached past the check either";
}

}  // namespace
}  // namespace trifuse::learned
