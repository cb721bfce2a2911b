// Writes the seed corpus of checkpoint_fuzzer: real checkpoints of fuzz/checkpoint_model.yaml,
// trained through the public learned_net on a small synthetic set. Three kinds, so the fuzzer
// starts from every shape a checkpoint file takes: finished with validation (AdamW state, best
// weights, a calibration), finished without validation (SGD), and stopped after one of three
// epochs (no calibration yet); and one LibTorch archive that is not a trifuse checkpoint.
//
//   build-fuzz/fuzz/checkpoint_seeds fuzz/corpus/checkpoint_fuzzer
#include <filesystem>
#include <iostream>

#include "checkpoint_fuzz.hpp"
#include <torch/serialize.h>

#include "trifuse/core/labelled_source.hpp"

namespace {

namespace fs = std::filesystem;
using namespace trifuse;

class SmallSource : public LabelledSource {
 public:
  SmallSource() {
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 6; ++k) {
        Observation o = fuzz::checkpoint_probe_observation();
        o.source = "case" + std::to_string(c);
        o.t_s = k;
        o.ranges->range_m = Eigen::Vector4d(0.8 + 0.4 * c, 0.85 + 0.4 * c, std::nan(""), 0.9 + 0.4 * c);
        o.pressure->p_rel_pa.array() += 5.0 * c + k;
        GroundTruth t;
        t.x_m = 0.6 + 0.3 * c;
        t.y_m = 0.8 + 0.4 * c + 0.01 * k;
        t.direction = static_cast<Direction>(c);
        items_.push_back({o, t});
      }
  }
  std::size_t size() const override { return items_.size(); }
  void for_each(const Visitor& visit) const override {
    for (const auto& [o, t] : items_) visit(o, t);
  }

 private:
  std::vector<std::pair<Observation, GroundTruth>> items_;
};

learned::LearnedEstimatorOptions base_options(const fs::path& dir) {
  learned::LearnedEstimatorOptions o;
  o.model = TRIFUSE_FUZZ_CHECKPOINT_MODEL;
  o.checkpoint_dir = dir.string();
  o.preprocess_workers = 1;
  o.train.batch_size = 4;
  o.train.threads = 1;
  o.train.loader_workers = 0;
  o.train.validation_every = 3;
  return o;
}

void train_into(const fs::path& out, const std::string& seed_name, learned::LearnedEstimatorOptions o, int stop_after) {
  fs::remove_all(o.checkpoint_dir);
  learned::LearnedEstimator net("seed", o, SensorRig::paper_default(), "checkpoint_seeds");
  if (stop_after > 0)
    net.set_progress({nullptr, nullptr, [stop_after](const learned::EpochRecord& r) {
                        if (r.epoch == stop_after) learned::training_stop_flag() = true;
                      }});
  try {
    net.fit(SmallSource{});
  } catch (const learned::TrainingStopped&) {
    learned::training_stop_flag() = false;
  }
  const fs::path seed = out / seed_name;
  fs::copy_file(fs::path(o.checkpoint_dir) / "checkpoint.pt", seed, fs::copy_options::overwrite_existing);
  std::cout << seed.string() << ": " << fs::file_size(seed) << " bytes\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: checkpoint_seeds OUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  fs::create_directories(out);
  const fs::path work = fs::temp_directory_path() / "trifuse-checkpoint-seeds";
  try {
    auto adamw = base_options(work);
    adamw.train.epochs = 2;
    adamw.train.optimizer = learned::OptimizerKind::kAdamW;
    adamw.train.schedule = learned::LrSchedule::kOneCycle;
    train_into(out, "finished_adamw_validated.pt", adamw, 0);

    auto sgd = base_options(work);
    sgd.train.epochs = 1;
    sgd.train.validation = learned::ValidationSplit::kNone;
    train_into(out, "finished_sgd_unvalidated.pt", sgd, 0);

    auto stopped = base_options(work);
    stopped.train.epochs = 3;
    train_into(out, "stopped_after_epoch_1.pt", stopped, 1);

    torch::serialize::OutputArchive foreign;
    foreign.write("weights", torch::arange(6, torch::kFloat32));
    foreign.save_to((out / "foreign_archive.pt").string());
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  fs::remove_all(work);
  return 0;
}
