// Latency of acoustic_trilateration's estimate() (goal <= 50 us):
// - on synthetic pings: a leader heard by three beams (the end wall by the fourth), near and far,
//   with the default heading hypotheses and with one (the default, unfitted calibration). The
//   synthetic leader is a flat tail without the frame's posts, so the estimator is told that a
//   silent beam says nothing about posts (silent_cone_excludes_posts off, flat_tail()); with
//   the default it would rule out the true pose wherever a post it expects sits in a silent cone;
// - BM_EstimateFittedFrames: the estimator fitted on every other frame of a simulated dataset
//   (its local echo offsets, temperatures and scales in use), timed over the other frames in turn,
//   as a vehicle runs it; BM_EstimateFittedFramesNoAlternatives the same without the association
//   alternatives, BM_EstimateFittedFramesNoBodyPostSearch without the body-post seeds and the
//   alternatives beside the cones (their costs, as ratios in one run). The dataset is a small simulation (3 x 2
//   locations, L/S/R, 8 frames a case), or TRIFUSE_BENCH_DATASET=DIR, e.g. a cached quick
//   dataset under out/cache.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include <unistd.h>

#include "trifuse/core/labelled_source.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/data/dataset_source.hpp"
#include "trifuse/eval/simulated_dataset.hpp"
#include "trifuse/geometry/acoustic_trilateration.hpp"
#include "trifuse/sim/simulator.hpp"

namespace {

using trifuse::Observation;
using trifuse::RangeReadings;
using trifuse::SensorRig;
using trifuse::geometry::AcousticTrilateration;
using trifuse::geometry::AcousticTrilaterationOptions;

// Ranges of a flat tail at (x, y) (head depth) for the rangers whose cone holds it, else the end wall.
Observation pings(const SensorRig& rig, double x, double y) {
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  Observation obs;
  RangeReadings r;
  r.range_m.resize(static_cast<Eigen::Index>(rig.rangers.size()));
  r.age_s = Eigen::VectorXd::Zero(r.range_m.size());
  for (std::size_t i = 0; i < rig.rangers.size(); ++i) {
    const Eigen::Vector3d s = T * rig.rangers[i].position_head_m, a = T.linear() * rig.rangers[i].axis_head();
    const Eigen::Vector3d q(std::clamp(s.x(), x - 0.055, x + 0.055), y, T.translation().z());
    const bool in = std::acos((q - s).normalized().dot(a)) * 180 / M_PI < rig.rangers[i].half_angle_deg - 1;
    r.range_m[static_cast<Eigen::Index>(i)] = in ? (q - s).norm() + 0.002 * ((i % 2) ? 1 : -1) : 4.0 - s.y();
  }
  obs.ranges = r;
  return obs;
}

void run(benchmark::State& state, AcousticTrilaterationOptions options, double x, double y) {
  const SensorRig rig = SensorRig::paper_default();
  AcousticTrilateration est("acoustic", rig, std::move(options));
  const Observation obs = pings(rig, x, y);
  int valid = 0;
  for (auto _ : state) {
    const auto e = est.estimate(obs);
    valid += e.valid;
    benchmark::DoNotOptimize(e);
  }
  state.counters["valid"] = benchmark::Counter(valid, benchmark::Counter::kAvgIterations);
}

// The options for the synthetic leader: no frame posts that could echo.
AcousticTrilaterationOptions flat_tail() {
  AcousticTrilaterationOptions o;
  o.hull.model_posts = false;
  return o;
}

void BM_EstimateNear(benchmark::State& s) { run(s, flat_tail(), 1.05, 1.0); }
void BM_EstimateFar(benchmark::State& s) { run(s, flat_tail(), 1.1, 2.9); }
void BM_EstimateFarOneHeading(benchmark::State& s) {
  AcousticTrilaterationOptions o = flat_tail();
  o.heading_hypotheses_deg = {0.0};
  run(s, o, 1.1, 2.9);
}

// Cheaper sweeps far away: (starts per heading, seed step in degrees).
void BM_EstimateFarCheap(benchmark::State& s) {
  AcousticTrilaterationOptions o = flat_tail();
  o.starts = static_cast<int>(s.range(0));
  o.seed_step_deg = static_cast<double>(s.range(1));
  run(s, o, 1.1, 2.9);
}

// Frames of a dataset, loaded once: numeric streams only.
struct Frames {
  SensorRig rig;
  std::vector<Observation> obs;
  std::vector<trifuse::GroundTruth> truth;
};

// The small simulated dataset (in a temporary directory, removed once read), or TRIFUSE_BENCH_DATASET.
const Frames& frames() {
  static const Frames f = [] {
    namespace fs = std::filesystem;
    std::string dir;
    fs::path tmp;
    if (const char* d = std::getenv("TRIFUSE_BENCH_DATASET")) {
      dir = d;
    } else {
      tmp = fs::temp_directory_path() / ("trifuse_acoustic_bench_" + std::to_string(::getpid()));
      fs::remove_all(tmp);
      fs::create_directories(tmp);
      std::ofstream((tmp / "sim.yaml").string())
          << "seed: 5\nvariant: paper\ncases:\n  grid_x_m: [0.8, 1.0, 1.2]\n  grid_y_m: [0.9, 2.9]\n"
             "timeline:\n  still_water_s: 30\n  camera_start_after_run_s: 32\n  frames_per_case: 8\n"
             "camera:\n  width_px: 64\n  height_px: 48\n";
      const trifuse::sim::Simulator simulator(trifuse::sim::SimConfig::load((tmp / "sim.yaml").string()));
      dir = (tmp / "data").string();
      trifuse::eval::simulate_dataset(simulator, dir);
    }
    trifuse::data::ObservationOptions o;
    o.camera = false;
    o.load_images = false;
    trifuse::data::DatasetReader reader(dir);
    Frames out{reader.header().rig, {}, {}};
    trifuse::data::DatasetSource(reader, o).for_each([&](const Observation& obs, const trifuse::GroundTruth& t) {
      out.obs.push_back(obs);
      out.truth.push_back(t);
    });
    if (!tmp.empty()) fs::remove_all(tmp);
    return out;
  }();
  return f;
}

// Every other frame, as a LabelledSource.
class EveryOther : public trifuse::LabelledSource {
 public:
  explicit EveryOther(const Frames& f) : f_(f) {}
  std::size_t size() const override { return (f_.obs.size() + 1) / 2; }
  void for_each(const Visitor& visit) const override {
    for (std::size_t i = 0; i < f_.obs.size(); i += 2) visit(f_.obs[i], f_.truth[i]);
  }

 private:
  const Frames& f_;
};

void fitted_frames(benchmark::State& state, AcousticTrilaterationOptions options) {
  const Frames& f = frames();
  AcousticTrilateration est("acoustic", f.rig, std::move(options));
  est.fit(EveryOther(f));
  std::size_t i = 1;
  int valid = 0;
  for (auto _ : state) {
    const auto e = est.estimate(f.obs[i]);
    valid += e.valid;
    benchmark::DoNotOptimize(e);
    i = i + 2 < f.obs.size() ? i + 2 : 1;
  }
  state.counters["valid"] = benchmark::Counter(valid, benchmark::Counter::kAvgIterations);
  state.counters["frames"] = static_cast<double>(f.obs.size() / 2);
}

void BM_EstimateFittedFrames(benchmark::State& s) { fitted_frames(s, {}); }
// The same without the association alternatives (association_alternatives: none), for the ratio.
void BM_EstimateFittedFramesNoAlternatives(benchmark::State& s) {
  AcousticTrilaterationOptions o;
  o.association_alternatives = trifuse::geometry::AssociationAlternatives::kNone;
  fitted_frames(s, o);
}

// The same without the body-post seeds and the alternatives beside the cones
// (mixed_post_seeds: false, alternative_cone_slack_deg: 0): their cost, as a ratio in one run.
void BM_EstimateFittedFramesNoBodyPostSearch(benchmark::State& s) {
  AcousticTrilaterationOptions o;
  o.mixed_post_seeds = false;
  o.alternative_cone_slack_deg = 0.0;
  fitted_frames(s, o);
}

}  // namespace

BENCHMARK(BM_EstimateFittedFrames)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimateFittedFramesNoBodyPostSearch)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimateFittedFramesNoAlternatives)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimateNear)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimateFar)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimateFarOneHeading)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimateFarCheap)->Args({1, 1})->Args({3, 3})->Args({1, 3})->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
