// Latency of StereoTriangulation::estimate() for one stereo pair (goal: <= 50 ms at 640x480).
//
// Two inputs: a synthetic textured pair (a textured box 0.9 m ahead of a textured plane at 3 m,
// ray-traced per eye here), and, when a dataset is found (TRIFUSE_STEREO_BENCH_DATA, default
// /work/data/quick), frame 30 of case x100_y090_S at its own 320x240 and resized to 640x480.
// The per-size geometry (rectification maps, background disparity) is built before timing.
//
//   build/bin/stereo_triangulation_benchmark --benchmark_counters_tabular=true
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/geometry/stereo_triangulation.hpp"

namespace {

using trifuse::Observation;
using trifuse::SensorRig;
using trifuse::StereoImages;

SensorRig bench_rig() {
  SensorRig rig = SensorRig::paper_default();
  rig.T_world_head.translation_m = {1.0, 0.5, 0.25};
  rig.camera.intrinsics = trifuse::PinholeIntrinsics{};
  rig.camera.intrinsics.fx_px = rig.camera.intrinsics.fy_px = 213.28;
  rig.camera.T_head_left.translation_m = {-0.03, 0.0, 0.07};
  rig.camera.T_head_right.translation_m = {0.03, 0.0, 0.07};
  return rig;
}

double noise(double a, double b, double cell, std::uint64_t seed) {
  auto h = [seed](std::int64_t i, std::int64_t j) {
    std::uint64_t x = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full ^ seed;
    x ^= x >> 31;
    x *= 0xBF58476D1CE4E5B9ull;
    x ^= x >> 29;
    return static_cast<double>(x & 0xFFFF) / 65535.0;
  };
  const double x = a / cell, y = b / cell;
  const auto i = static_cast<std::int64_t>(std::floor(x)), j = static_cast<std::int64_t>(std::floor(y));
  const double fx = x - i, fy = y - j;
  return (1 - fy) * ((1 - fx) * h(i, j) + fx * h(i + 1, j)) + fy * ((1 - fx) * h(i, j + 1) + fx * h(i + 1, j + 1));
}

cv::Mat render_eye(const SensorRig& rig, double eye_x, int w, int hgt) {
  const auto k = rig.camera.intrinsics.scaled_to(w, hgt);
  const double cam_z = 0.32, box_depth = 0.9, far = 3.0;
  cv::Mat img(hgt, w, CV_8UC3);
  for (int v = 0; v < hgt; ++v)
    for (int u = 0; u < w; ++u) {
      const double rx = (u - k.cx_px) / k.fx_px, ry = (v - k.cy_px) / k.fy_px;
      const double bx = eye_x + rx * box_depth, bz = cam_z - ry * box_depth;
      const double g = std::abs(bx - 1.0) <= 0.06 && bz >= 0.2 && bz <= 0.3
                           ? 40 + 180 * noise(bx, bz, 0.006, 1)
                           : 60 + 150 * noise(eye_x + rx * far, cam_z - ry * far, 0.03, 2);
      img.at<cv::Vec3b>(v, u) = cv::Vec3b::all(cv::saturate_cast<uchar>(g));
    }
  return img;
}

trifuse::geometry::StereoTriangulationOptions bench_options() {
  trifuse::geometry::StereoTriangulationOptions o;
  o.foreground.environment.pool.size_y_m = 3.6;  // end wall just behind the synthetic far plane
  return o;
}

void run(benchmark::State& state, const SensorRig& rig, const trifuse::geometry::StereoTriangulationOptions& options,
         const Observation& obs) {
  trifuse::geometry::StereoTriangulation est("stereo", options, rig);
  trifuse::Estimate e = est.estimate(obs);  // builds the per-size geometry
  for (auto _ : state) {
    e = est.estimate(obs);
    benchmark::DoNotOptimize(e);
  }
  state.counters["valid"] = e.valid ? 1.0 : 0.0;
  state.counters["width_px"] = obs.stereo->left.cols;
}

void BM_SyntheticPair(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0));
  const SensorRig rig = bench_rig();
  Observation obs;
  obs.stereo = StereoImages{render_eye(rig, 0.97, w, w * 3 / 4), render_eye(rig, 1.03, w, w * 3 / 4)};
  run(state, rig, bench_options(), obs);
}
BENCHMARK(BM_SyntheticPair)->Arg(320)->Arg(640)->Unit(benchmark::kMillisecond);

std::string dataset_dir() {
  const char* d = std::getenv("TRIFUSE_STEREO_BENCH_DATA");
  return d != nullptr && *d != '\0' ? d : "/work/data/quick";
}

void BM_DatasetPair(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0));
  const trifuse::data::DatasetReader reader(dataset_dir());
  const SensorRig rig = reader.header().rig;
  StereoImages im = reader.open_case("x100_y090_S").load_images(30);
  if (im.left.cols != w) {
    cv::resize(im.left, im.left, cv::Size(w, w * 3 / 4), 0, 0, cv::INTER_LINEAR);
    cv::resize(im.right, im.right, cv::Size(w, w * 3 / 4), 0, 0, cv::INTER_LINEAR);
  }
  Observation obs;
  obs.stereo = im;
  run(state, rig, trifuse::geometry::StereoTriangulationOptions{}, obs);
}

// Registered only when the dataset (and its case) is there.
const bool kDatasetRegistered = [] {
  if (!std::filesystem::exists(std::filesystem::path(dataset_dir()) / "cases" / "x100_y090_S")) return false;
  benchmark::RegisterBenchmark("BM_DatasetPair", BM_DatasetPair)->Arg(320)->Arg(640)->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
