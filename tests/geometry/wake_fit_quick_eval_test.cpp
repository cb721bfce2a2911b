// A development measurement of wake_fit on a simulated dataset (disabled: it reads a dataset
// directory and takes a minute). Run it with
//   TRIFUSE_WAKE_EVAL_DATA=/work/data/quick build/tests/trifuse_geometry_tests \
//     --gtest_also_run_disabled_tests --gtest_filter='*WakeFitQuickEval*'
// Splits: frames 0-29 of every case for training and 30-39 for testing ("frames"); and whole
// locations held out, (ix + iy) % 3 == 0 over the grid ("locations"). wake_at_ports as eval
// defines it: max over ports of RMS(p_rel over the window) / SD of the case's still-water samples
// >= 2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "trifuse/data/case_reader.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/data/dataset_source.hpp"
#include "trifuse/geometry/wake_fit.hpp"
#include "geometry/wake_solver.hpp"

namespace trifuse::geometry {
namespace {

data::ObservationOptions pressure_only() {
  data::ObservationOptions o;
  o.camera = false;
  o.acoustic = false;
  o.load_images = false;
  return o;
}

Eigen::VectorXd still_sd(const data::CaseReader& c) {
  const Eigen::VectorXd base = c.baseline_pa();
  Eigen::VectorXd s2 = Eigen::VectorXd::Zero(base.size());
  int n = 0;
  for (const auto& r : c.pressure())
    if (r.still) s2 += (r.p_abs_pa - base).array().square().matrix(), ++n;
  return (s2 / n).cwiseSqrt();
}

struct Tally {
  int n = 0, valid = 0, correct = 0;
  int covered = 0;
  double se = 0.0;
};

struct Split {
  std::string name;
  std::vector<std::string> train_cases, test_cases;
  std::vector<std::vector<std::size_t>> train_frames, test_frames;
};

void run_split(const data::DatasetReader& reader, const Split& split) {
  WakeFitOptions o;
  WakeFitEstimator est("wake_fit", o, reader.header().rig);
  const data::DatasetSource train(reader, split.train_cases, split.train_frames, pressure_only());
  est.fit(train);
  const auto& c = est.calibrated();
  std::printf("[%s] calibrated: spread %.3f core %.4f strength %.4g turb %.3f width %.2f side %.2f height %.4f "
              "model_err %.3f T %.3g covscale %.3g | noise mean_sd %.2f ports_mean_sd %.2f fl %.2f fl_sd %.2f\n",
              split.name.c_str(), c.jet.spread_rate, c.jet.core_radius_m, c.jet.strength_m2_per_s,
              c.jet.turbulence_intensity, c.jet.turbulence_width_ratio, c.jet.side_coefficient, c.jet.jet_height_m,
              c.model_error_fraction, c.temperature, c.covariance_scale, c.noise.port_mean_sd_pa,
              c.noise.ports_mean_sd_pa, c.noise.still_fluct_pa, c.noise.fluct_sd_pa);
  Tally wake, nowake, far;
  std::map<int, Tally> rows;
  std::map<std::string, Tally> per_case;
  std::vector<double> lat;
  for (std::size_t i = 0; i < split.test_cases.size(); ++i) {
    const data::CaseReader cr = reader.open_case(split.test_cases[i]);
    const Eigen::VectorXd sd = still_sd(cr);
    for (std::size_t f : split.test_frames[i]) {
      const Observation obs = cr.observation(f, pressure_only());
      const GroundTruth t = cr.truth_at(obs.t_s);
      const Eigen::MatrixXd& p = obs.pressure->p_rel_pa;
      const double ratio = ((p.array().square().rowwise().mean().sqrt()).matrix().cwiseQuotient(sd)).maxCoeff();
      const bool at_ports = ratio >= 2.0;
      const Estimate e = est.estimate(obs);
      lat.push_back(e.timings.total_ms);
      if (std::getenv("TRIFUSE_WAKE_EVAL_DEBUG") && e.valid && f == split.test_frames[i].back()) {
        std::printf("  %s: det %.1f P %.2f %.2f %.2f est (%.3f, %.3f)\n", cr.id().c_str(),
                    est.detection_statistic(*obs.pressure), e.direction_prob[0], e.direction_prob[1],
                    e.direction_prob[2], e.position_world_m.x(), e.position_world_m.y());
        for (int h = 0; h < 3; ++h) {
          const auto fit = est.fit_hypothesis(*obs.pressure, h);
          std::printf("    h%d ok %d cost %.2f pose %.3f %.3f %.1fdeg %.2f sd %.3f %.3f\n", h, fit.ok, fit.cost,
                      fit.pose[0], fit.pose[1], fit.pose[2] * 180 / M_PI, fit.pose[3],
                      std::sqrt(fit.covariance_m2(0, 0)), std::sqrt(fit.covariance_m2(1, 1)));
          if (std::getenv("TRIFUSE_WAKE_EVAL_DEBUG")[0] == '2') {
            const auto g = wake::port_geometry(reader.header().rig, c);
            const auto cc = wake::pack(c.jet);
            std::vector<double> m(9), v(9);
            const std::array<double, 4> tp = {t.x_m, t.y_m, t.heading_rad, 0.0};
            wake::predict(g, wake::jets_for(h), h == static_cast<int>(t.direction) ? tp.data() : fit.pose.data(),
                          cc.data(), m.data(), v.data());
            wake::WindowFeatures wf;
            wake::window_features(*obs.pressure, 9, WakeFitOptions{}, wf);
            std::printf("      %s obs mean", h == static_cast<int>(t.direction) ? "TRUTH" : "fit");
            for (int k = 0; k < 9; ++k) std::printf(" %5.1f/%5.1f", wf.mean_pa[k], m[k]);
            std::printf("\n      fl");
            for (int k = 0; k < 9; ++k) std::printf(" %5.1f/%5.1f", wf.fluct_pa[k], std::sqrt(c.noise.still_fluct_pa * c.noise.still_fluct_pa + v[k]));
            std::printf("\n");
          }
        }
      }
      const bool correct = e.valid && classify_direction(e.d) == t.direction;
      double err2 = 0;
      bool cov = false;
      if (e.valid) {
        const Eigen::Vector2d d = e.position_world_m - Eigen::Vector2d(t.x_m, t.y_m);
        err2 = d.squaredNorm();
        cov = d.dot(e.covariance_m2.ldlt().solve(d)) <= 5.991;
      }
      for (Tally* k : {at_ports ? &wake : &nowake, &per_case[cr.id()]}) {
        k->n++, k->valid += e.valid, k->correct += correct, k->covered += cov, k->se += err2;
      }
      if (t.y_m >= 1.7 - 1e-9) far.n++, far.valid += e.valid;
      Tally& r = rows[static_cast<int>(std::lround(t.y_m * 100))];
      r.n++, r.valid += e.valid, r.correct += correct, r.covered += cov, r.se += err2;
    }
  }
  auto frac = [](int a, int b) { return b > 0 ? static_cast<double>(a) / b : NAN; };
  std::printf("[%s] wake_at_ports: n %d valid %.3f dir_acc %.3f coverage %.3f rmse %.3f m\n", split.name.c_str(),
              wake.n, frac(wake.valid, wake.n), frac(wake.correct, wake.valid), frac(wake.covered, wake.valid),
              std::sqrt(wake.se / std::max(1, wake.valid)));
  std::printf("[%s] no wake: n %d valid %.3f dir_acc %.3f | y>=1.7: n %d invalid %.3f\n", split.name.c_str(),
              nowake.n, frac(nowake.valid, nowake.n), frac(nowake.correct, nowake.valid), far.n,
              1.0 - frac(far.valid, far.n));
  int all_valid = 0, all_cov = 0;
  for (const auto& [y, r] : rows) {
    all_valid += r.valid, all_cov += r.covered;
    std::printf("[%s] row y%03d: n %d valid %.3f dir_acc %.3f rmse %.3f m coverage %.3f\n", split.name.c_str(), y,
                r.n, frac(r.valid, r.n), frac(r.correct, r.valid), std::sqrt(r.se / std::max(1, r.valid)),
                frac(r.covered, r.valid));
  }
  std::printf("[%s] coverage95 over all valid: %.3f (%d valid)\n", split.name.c_str(), frac(all_cov, all_valid),
              all_valid);
  for (const auto& [id, r] : per_case)
    if (r.valid > 0)
      std::printf("[%s]   %s valid %d/%d dir %d cov %d rmse %.3f\n", split.name.c_str(), id.c_str(), r.valid, r.n,
                  r.correct, r.covered, std::sqrt(r.se / r.valid));
  std::sort(lat.begin(), lat.end());
  std::printf("[%s] latency median %.3f ms p95 %.3f ms\n", split.name.c_str(), lat[lat.size() / 2],
              lat[lat.size() * 95 / 100]);
}

TEST(WakeFitQuickEval, DISABLED_QuickDataset) {
  const char* dir = std::getenv("TRIFUSE_WAKE_EVAL_DATA");
  const data::DatasetReader reader(dir ? dir : "/work/data/quick");
  Split frames{"frames", {}, {}, {}, {}};
  Split locations{"locations", {}, {}, {}, {}};
  std::vector<std::size_t> first30, last10, all;
  for (std::size_t f = 0; f < 40; ++f) (f < 30 ? first30 : last10).push_back(f), all.push_back(f);
  std::set<double> xs, ys;
  for (const auto& id : reader.case_ids()) {
    const auto t = reader.open_case(id).header().truth;
    xs.insert(t.x_m), ys.insert(t.y_m);
  }
  for (const auto& id : reader.case_ids()) {
    const auto t = reader.open_case(id).header().truth;
    frames.train_cases.push_back(id), frames.train_frames.push_back(first30);
    frames.test_cases.push_back(id), frames.test_frames.push_back(last10);
    const long ix = std::distance(xs.begin(), xs.find(t.x_m)), iy = std::distance(ys.begin(), ys.find(t.y_m));
    const bool test = (ix + iy) % 3 == 0;
    (test ? locations.test_cases : locations.train_cases).push_back(id);
    (test ? locations.test_frames : locations.train_frames).push_back(all);
  }
  run_split(reader, frames);
  run_split(reader, locations);
}

}  // namespace
}  // namespace trifuse::geometry
