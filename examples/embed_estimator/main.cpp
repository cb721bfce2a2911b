// Embeds a trifuse estimator as vehicle software would: build the estimator a config names,
// calibrate it once, then feed it one Observation at a time and use each Estimate.
//
//   embed_estimator CONFIG.yaml DATASET_DIR [CASE_ID]
//
// Here the observations come from a recorded (or simulated) dataset; on a vehicle they would be
// assembled from the drivers: a stereo pair, the latest range of each ranger, a pressure window.
// A vehicle does not fit at start-up: it loads an estimator `trifuse fit` saved, e.g.
//   trifuse fit configs/experiments/geometric.yaml -e acoustic_trilateration --out out/fitted/acoustic
// with `estimator: {file: out/fitted/acoustic/estimator.yaml}` (relative to this config) and
// `fit_fraction: 0`.
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/data/dataset_source.hpp"
#include "trifuse/eval/builtin_estimators.hpp"

namespace {

struct EmbedConfig {
  YAML::Node estimator = YAML::Node(YAML::NodeType::Map);
  double fit_fraction = 0.5;
  template <class V>
  void fields(V& v) {
    v("estimator", estimator, "the estimator: {type: ..., ...options}, or {file: ...} saved by trifuse fit");
    v("fit_fraction", fit_fraction, "share of each case's first frames used to calibrate (0: none)");
  }
  std::vector<trifuse::Problem> validate() const {
    trifuse::Problems p;
    p.require(estimator.IsMap() && (estimator["type"].IsDefined() || estimator["file"].IsDefined()), "estimator",
              "must be a mapping with a type, or {file: ...} naming an estimator saved by trifuse fit");
    p.require(fit_fraction >= 0 && fit_fraction < 1, "fit_fraction", "must be in [0, 1)");
    return p.take();
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s CONFIG.yaml DATASET_DIR [CASE_ID]\n", argv[0]);
    return 2;
  }
  try {
    const auto cfg = trifuse::config::load<EmbedConfig>(trifuse::config::load_file(argv[1]), argv[1]);
    const trifuse::data::DatasetReader dataset(argv[2]);
    auto estimator = trifuse::eval::builtin_registry().create(cfg.estimator, dataset.header().rig, argv[1], "estimator");

    std::vector<std::string> cases = dataset.case_ids();
    if (argc > 3) cases = {argv[3]};
    // Calibrate once on the first frames of every case (a saved estimator keeps its calibration).
    if (cfg.fit_fraction > 0) {
      std::vector<std::vector<std::size_t>> frames;
      for (const auto& id : dataset.case_ids()) {
        const auto n = dataset.open_case(id).frame_count();
        std::vector<std::size_t> f;
        for (std::size_t i = 0; i < static_cast<std::size_t>(cfg.fit_fraction * static_cast<double>(n)); ++i) f.push_back(i);
        frames.push_back(f);
      }
      estimator->fit(trifuse::data::DatasetSource(dataset, dataset.case_ids(), frames));
    }
    std::printf("estimator %s on %zu case(s)\n", estimator->name().c_str(), cases.size());
    std::printf("case,t_s,valid,x_m,y_m,sd_x_m,sd_y_m,d,reason\n");
    std::size_t valid = 0, total = 0;
    for (const auto& id : cases) {
      const auto c = dataset.open_case(id);
      estimator->reset();  // a new sequence
      const auto first = static_cast<std::size_t>(cfg.fit_fraction * static_cast<double>(c.frame_count()));
      for (std::size_t f = first; f < c.frame_count(); ++f) {
        const trifuse::Observation obs = c.observation(f);
        const trifuse::Estimate e = estimator->estimate(obs);  // never throws
        ++total;
        if (e.valid) {
          ++valid;
          std::printf("%s,%.3f,1,%.4f,%.4f,%.4f,%.4f,%.3f,\n", id.c_str(), obs.t_s, e.position_world_m.x(),
                      e.position_world_m.y(), std::sqrt(e.covariance_m2(0, 0)), std::sqrt(e.covariance_m2(1, 1)), e.d);
        } else {
          std::printf("%s,%.3f,0,,,,,,\"%s\"\n", id.c_str(), obs.t_s, e.invalid_reason.c_str());
        }
      }
    }
    std::printf("valid %zu of %zu observations\n", valid, total);
    return 0;
  } catch (const trifuse::ConfigError& e) {
    for (const auto& p : e.problems()) std::fprintf(stderr, "embed_estimator: %s\n", p.c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "embed_estimator: %s\n", e.what());
    return 1;
  }
}
