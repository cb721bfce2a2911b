// Development measurement of acoustic_trilateration on a simulated dataset (disabled: it needs
// the quick dataset on disk). It computes the harness's definitions (beams_seeing from the
// target envelope, crlb_m from each case's own range noise, RMSE, coverage95, valid fraction)
// per grid row for a fit/test split of frames and for held-out locations, and the range-only
// bound of the leader as an extended target beside the harness's point-target one. Run:
//   TRIFUSE_QUICK_DATASET=/work/data/quick build/tests/trifuse_geometry_tests \
//     --gtest_also_run_disabled_tests --gtest_filter='*AcousticQuickEval*'
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "geometry/acoustic_echo_model.hpp"
#include "geometry/acoustic_heading_fit.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/geometry/acoustic_trilateration.hpp"

namespace trifuse::geometry {
namespace {

struct Frame {
  Observation obs;
  GroundTruth truth;
  int beams_seeing = 0;
  double crlb_trace = NAN;  // trace(J^-1), NaN when J is singular
  std::vector<double> sigma_m;  // each ranger's range noise, from the case's own echoes
  std::vector<bool> sees;       // each ranger's cone holds the target's envelope
  int location = 0;  // checkerboard index (ix + iy) of the grid location
  int frame = 0;
};

double robust_sigma(const std::vector<double>& v) {
  std::vector<double> f;
  for (double x : v)
    if (std::isfinite(x)) f.push_back(x);
  if (f.empty()) return NAN;
  auto med = [](std::vector<double> a) {
    std::sort(a.begin(), a.end());
    const std::size_t n = a.size();
    return n % 2 ? a[n / 2] : 0.5 * (a[n / 2 - 1] + a[n / 2]);
  };
  const double m = med(f);
  std::vector<double> near;
  for (double x : f)
    if (std::abs(x - m) <= 0.05) near.push_back(x);
  const double mn = med(near);
  std::vector<double> d;
  for (double x : near) d.push_back(std::abs(x - mn));
  return 1.4826 * med(d);
}

bool ranger_sees(const Ranger& r, const Eigen::Isometry3d& T, const GroundTruth& t, double z) {
  const Eigen::Vector3d o = T * r.position_head_m, ax = (T.linear() * r.axis_head()).normalized();
  const Eigen::Vector3d f(-std::sin(t.heading_rad), std::cos(t.heading_rad), 0), l(std::cos(t.heading_rad), std::sin(t.heading_rad), 0);
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d q = Eigen::Vector3d(t.x_m, t.y_m, z) + 0.31 * i / 6.0 * f + (-0.075 + 0.15 * j / 4.0) * l +
                                  Eigen::Vector3d(0, 0, -0.055 + 0.055 * k);
        const Eigen::Vector3d v = q - o;
        const double ang = std::acos(std::clamp(v.normalized().dot(ax), -1.0, 1.0)) * 180.0 / M_PI;
        if (ang <= r.half_angle_deg && v.norm() >= r.min_range_m && v.norm() <= r.max_range_m) return true;
      }
  return false;
}

std::vector<Frame> load(const data::DatasetReader& reader) {
  const SensorRig& rig = reader.header().rig;
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  data::ObservationOptions oo;
  oo.load_images = false;
  oo.camera = false;
  oo.pressure = false;
  std::vector<Frame> out;
  int location = 0;
  for (const auto& id : reader.case_ids()) {
    const auto c = reader.open_case(id);
    std::vector<std::vector<double>> per(rig.rangers.size());
    for (const auto& row : c.acoustic()) per[static_cast<std::size_t>(row.sensor)].push_back(row.range_m);
    std::vector<double> sigma;
    for (const auto& v : per) sigma.push_back(robust_sigma(v));
    const GroundTruth truth = c.header().truth;
    const std::vector<double> rows = {0.7, 0.9, 1.7, 1.9, 2.9, 3.1};
    int iy = 0;
    for (std::size_t k = 0; k < rows.size(); ++k)
      if (std::abs(truth.y_m - rows[k]) < 0.05) iy = static_cast<int>(k);
    location = static_cast<int>(std::lround((truth.x_m - 0.4) / 0.2)) + iy;
    std::vector<bool> sees;
    int n_see = 0;
    for (const auto& r : rig.rangers) {
      sees.push_back(ranger_sees(r, T, truth, T.translation().z()));
      n_see += sees.back();
    }
    for (std::size_t f = 0; f < c.frame_count(); ++f) {
      Frame fr;
      fr.obs = c.observation(f, oo);
      fr.truth = c.truth_at(fr.obs.t_s);
      fr.beams_seeing = n_see;
      fr.location = location;
      fr.frame = static_cast<int>(f);
      fr.sigma_m = sigma;
      fr.sees = sees;
      Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
      for (std::size_t i = 0; i < rig.rangers.size(); ++i) {
        if (!sees[i] || !fr.obs.ranges || !std::isfinite(fr.obs.ranges->range_m[static_cast<Eigen::Index>(i)])) continue;
        Eigen::Vector2d u = Eigen::Vector2d(truth.x_m, truth.y_m) - (T * rig.rangers[i].position_head_m).head<2>();
        u.normalize();
        J += u * u.transpose() / (sigma[i] * sigma[i]);
      }
      if (std::abs(J.determinant()) > 1e-9 * J.trace() * J.trace() && J.trace() > 0) fr.crlb_trace = J.inverse().trace();
      out.push_back(std::move(fr));
    }
  }
  return out;
}

class Source : public LabelledSource {
 public:
  explicit Source(std::vector<const Frame*> f) : f_(std::move(f)) {}
  std::size_t size() const override { return f_.size(); }
  void for_each(const Visitor& v) const override {
    for (const Frame* f : f_) v(f->obs, f->truth);
  }

 private:
  std::vector<const Frame*> f_;
};

struct Acc {
  int n = 0, valid = 0, covered = 0, crlb_n = 0;
  double se = 0, crlb = 0;
};

void evaluate(const char* title, const SensorRig& rig, const std::vector<Frame>& all,
              const std::function<bool(const Frame&)>& is_test) {
  std::vector<const Frame*> train, test;
  for (const auto& f : all) (is_test(f) ? test : train).push_back(&f);
  AcousticTrilateration est("acoustic", rig, AcousticTrilaterationOptions{});
  est.fit(Source(train));
  // ACOUSTIC_ORACLE_HEADING: one single-hypothesis estimator per true heading (what known heading buys).
  std::map<int, std::unique_ptr<AcousticTrilateration>> oracle;
  if (std::getenv("ACOUSTIC_ORACLE_HEADING"))
    for (int h : {45, 0, -45}) {
      AcousticTrilaterationOptions o;
      o.heading_hypotheses_deg = {double(h)};
      oracle[h] = std::make_unique<AcousticTrilateration>("oracle", rig, o);
      oracle[h]->fit(Source(train));
    }
  const auto& c = est.calibration();
  std::printf("\n== %s: train %zu, test %zu; noise %.4f + %.5f r, model error %.4f, cov x%.2f (2 beams), post bias %.4f\n",
              title, train.size(), test.size(), c.noise.sigma_floor_m, c.noise.sigma_per_m, c.noise.model_error_m,
              c.covariance_scale_two_beams, c.post_bias_m);
  std::printf("   heading temperature per range band:");
  for (std::size_t b = 0; b < c.heading_temperature.size(); ++b)
    std::printf(" %.3f (%zu frames)", c.heading_temperature[b], c.heading_decisions[b]);
  std::printf("\n");
  std::printf("   covariance scale per range band:");
  for (double x : c.covariance_scale) std::printf(" %.2f", x);
  std::printf("\n");
  std::printf("   ranger bias mm:");
  for (double b : c.ranger_bias_m) std::printf(" %.2f", 1000 * b);
  std::printf("; aspect offset mm:");
  for (double b : c.aspect_offset_m) std::printf(" %.1f", 1000 * b);
  std::printf("\n");
  std::map<std::pair<std::string, int>, Acc> acc;
  int dir_ok = 0, dir_n = 0;
  for (const Frame* f : test) {
    const Estimate e = oracle.empty() ? est.estimate(f->obs)
                                      : oracle[static_cast<int>(std::lround(f->truth.heading_rad * 180 / M_PI))]->estimate(f->obs);
    const std::string g = f->beams_seeing >= 3 ? ">=3" : (f->beams_seeing == 2 ? "2" : "0-1");
    const int row = static_cast<int>(std::lround(f->truth.y_m * 100));
    for (auto key : {std::make_pair(g, row), std::make_pair(g, 0)}) {
      Acc& a = acc[key];
      ++a.n;
      if (std::isfinite(f->crlb_trace)) a.crlb += f->crlb_trace, ++a.crlb_n;
      if (!e.valid) continue;
      ++a.valid;
      const Eigen::Vector2d err = e.position_world_m - Eigen::Vector2d(f->truth.x_m, f->truth.y_m);
      a.se += err.squaredNorm();
      a.covered += err.dot(e.covariance_m2.inverse() * err) <= 5.991;
    }
    if (std::getenv("ACOUSTIC_DEBUG") && f->beams_seeing >= 3 && f->truth.y_m < std::atof(std::getenv("ACOUSTIC_DEBUG"))) {
      const double err = e.valid ? (e.position_world_m - Eigen::Vector2d(f->truth.x_m, f->truth.y_m)).norm() : NAN;
      std::printf("   %s f%02d truth (%.2f %.2f %+.0f) est (%.3f %.3f) err %.3f sd %.3f P %.2f %.2f %.2f %s| r:", f->obs.source.c_str(),
                  f->frame, f->truth.x_m, f->truth.y_m, f->truth.heading_rad * 180 / M_PI, e.position_world_m.x(),
                  e.position_world_m.y(), err, std::sqrt(e.covariance_m2.trace()), e.direction_prob[0], e.direction_prob[1],
                  e.direction_prob[2], e.valid ? "" : e.invalid_reason.c_str());
      const AcousticEchoModel model(rig, AcousticTrilaterationOptions{}, EnvironmentMap::from_pool({}));
      for (Eigen::Index i = 0; i < f->obs.ranges->range_m.size(); ++i) {
        const double r = f->obs.ranges->range_m[i];
        const auto a = model.associate(static_cast<int>(i), r, Eigen::Vector2d(f->truth.x_m, f->truth.y_m), f->truth.heading_rad,
                                       c, 0.03);
        std::printf(" %.3f[%s%+.1f]", r, a ? std::to_string(static_cast<int>(a->part)).c_str() : "-",
                    a ? 1000 * (a->corrected_range_m - a->model_range_m) : 0.0);
      }
      std::printf("\n");
      std::fflush(stdout);
      const bool trace = std::getenv("ACOUSTIC_TRACE_CASE") && f->obs.source == std::getenv("ACOUSTIC_TRACE_CASE");
      if (trace) setenv("ACOUSTIC_TRACE", "1", 1);
      std::vector<EchoClass> cls;
      model.classify(*f->obs.ranges, cls);
      const auto seeds = seed_positions(model, f->obs.ranges->range_m, cls);
      for (double h : {45.0, 0.0, -45.0}) {
        const auto hf = fit_heading(model, c, f->obs.ranges->range_m, cls, h * M_PI / 180, seeds, false);
        std::printf("      h %+3.0f solved %d xy (%.3f %.3f) score %.2f echoes %d viol %d | truth score %.2f |", h, hf.solved,
                    hf.xy.x(), hf.xy.y(), hf.score, hf.target_echoes, hf.cone_violations,
                    score_pose(model, c, f->obs.ranges->range_m, cls, Eigen::Vector2d(f->truth.x_m, f->truth.y_m), h * M_PI / 180));
        for (const auto& a : hf.association)
          if (a) std::printf(" %d:%+.1f", static_cast<int>(a->part), 1000 * (a->corrected_range_m - a->model_range_m));
          else std::printf(" -");
        std::printf("\n");
      }
      unsetenv("ACOUSTIC_TRACE");
    }
    if (e.valid && f->beams_seeing >= 3) dir_ok += e.direction() == f->truth.direction, ++dir_n;
  }
  if (std::getenv("ACOUSTIC_PER_CASE")) {
    std::map<std::string, std::vector<Eigen::Vector2d>> errs;
    std::map<std::string, double> crlb;
    for (const Frame* f : test) {
      if (f->beams_seeing < 3) continue;
      const Estimate e = oracle.empty() ? est.estimate(f->obs)
                                        : oracle[static_cast<int>(std::lround(f->truth.heading_rad * 180 / M_PI))]->estimate(f->obs);
      if (e.valid) errs[f->obs.source].push_back(e.position_world_m - Eigen::Vector2d(f->truth.x_m, f->truth.y_m));
      crlb[f->obs.source] = std::sqrt(f->crlb_trace);
    }
    for (const auto& [id, v] : errs) {
      Eigen::Vector2d m = Eigen::Vector2d::Zero();
      for (const auto& x : v) m += x;
      m /= static_cast<double>(v.size());
      double sd = 0;
      for (const auto& x : v) sd += (x - m).squaredNorm();
      sd = std::sqrt(sd / static_cast<double>(v.size()));
      std::printf("   case %s n %zu bias (%+.3f %+.3f) sd %.3f crlb %.3f\n", id.c_str(), v.size(), m.x(), m.y(), sd, crlb[id]);
    }
  }
  std::printf("   %-4s %5s %5s %8s %8s %6s %6s %6s\n", "beams", "row", "n", "rmse_m", "crlb_m", "ratio", "cov95", "valid");
  for (const auto& [k, a] : acc) {
    const double rmse = a.valid ? std::sqrt(a.se / a.valid) : NAN;
    const double crlb = a.crlb_n ? std::sqrt(a.crlb / a.crlb_n) : NAN;
    std::printf("   %-4s %5s %5d %8.4f %8.4f %6.2f %6.3f %6.3f\n", k.first.c_str(),
                k.second ? std::to_string(k.second).c_str() : "all", a.n, rmse, crlb, rmse / crlb,
                a.valid ? double(a.covered) / a.valid : NAN, double(a.valid) / a.n);
  }
  std::printf("   direction accuracy (>=3 beams, valid): %.3f of %d\n", dir_n ? double(dir_ok) / dir_n : NAN, dir_n);
}

// The harness's crlb_m is a point-target bound: u is the unit vector from the ranger to the
// leader's reference point. An echo off a surface moves with the leader along the unit vector
// from the ranger to the point it came off instead (the nearest point of the part the truth's
// association gives, in the estimator's own model), and those are less spread: the bound of the
// same ranges and noise for that extended target, per row (beams >= 3, the case's own noise,
// the beams that see the target and whose echo the model associates at the truth). Association
// ambiguity (hull or thruster) is not in it.
TEST(AcousticQuickEval, DISABLED_ExtendedTargetBoundPerRow) {
  const char* env = std::getenv("TRIFUSE_QUICK_DATASET");
  const data::DatasetReader reader(env ? env : "/work/data/quick");
  const SensorRig& rig = reader.header().rig;
  const AcousticTrilaterationOptions o;
  const AcousticEchoModel model(rig, o, EnvironmentMap::from_pool({}));
  const AcousticCalibration cal = default_calibration(o, rig.rangers.size());
  std::map<int, std::array<double, 3>> rows;  // row (cm): sum point bound^2, sum extended^2, n
  std::map<std::string, std::array<double, 3>> cases;  // the same per case (a protocol's test cases)
  for (const Frame& f : load(reader)) {
    if (f.beams_seeing < 3 || !std::isfinite(f.crlb_trace) || !f.obs.ranges) continue;
    RangeReadings readings;
    std::vector<EchoClass> classes;
    if (model.readings(*f.obs.ranges, readings) || model.classify(readings, classes)) continue;
    const Eigen::Vector2d xy(f.truth.x_m, f.truth.y_m);
    std::vector<std::optional<EchoAssociation>> a;
    score_pose(model, cal, readings.range_m, classes, xy, f.truth.heading_rad, &a);
    Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
    int used = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!a[i] || !f.sees[i] || !(f.sigma_m[i] > 0)) continue;
      const Eigen::Vector3d& o_i = model.beams()[i].origin_world_m;
      double q[3];
      hull_part_range(o.hull, a[i]->part, o_i, xy.x(), xy.y(), model.target_z_m(), HeadingAxes(f.truth.heading_rad), q);
      const Eigen::Vector3d v = Eigen::Vector3d(q[0], q[1], q[2]) - o_i;
      const Eigen::Vector2d g = v.head<2>() / v.norm();  // d(range) / d(leader's horizontal position)
      J += g * g.transpose() / (f.sigma_m[i] * f.sigma_m[i]);
      ++used;
    }
    if (used < 2 || !(std::abs(J.determinant()) > 1e-9 * J.trace() * J.trace())) continue;
    for (auto* r : {&rows[static_cast<int>(std::lround(f.truth.y_m * 10))], &cases[f.obs.source]}) {
      (*r)[0] += f.crlb_trace;
      (*r)[1] += J.inverse().trace();
      (*r)[2] += 1;
    }
  }
  std::printf("   %-12s %5s %10s %13s %6s\n", "case", "n", "point_m", "extended_m", "ratio");
  for (const auto& [id, r] : cases)
    std::printf("   %-12s %5.0f %10.4f %13.4f %6.2f\n", id.c_str(), r[2], std::sqrt(r[0] / r[2]), std::sqrt(r[1] / r[2]),
                std::sqrt(r[1] / r[0]));
  std::printf("   %5s %5s %10s %13s %6s\n", "row_m", "n", "point_m", "extended_m", "ratio");
  for (const auto& [row, r] : rows)
    std::printf("   %5.1f %5.0f %10.4f %13.4f %6.2f\n", row / 10.0, r[2], std::sqrt(r[0] / r[2]), std::sqrt(r[1] / r[2]),
                std::sqrt(r[1] / r[0]));
  EXPECT_FALSE(rows.empty());
}

TEST(AcousticQuickEval, DISABLED_PerRowAgainstCrlb) {
  const char* env = std::getenv("TRIFUSE_QUICK_DATASET");
  const data::DatasetReader reader(env ? env : "/work/data/quick");
  const auto all = load(reader);
  const SensorRig& rig = reader.header().rig;
  evaluate("frames 0-29 fit, 30-39 test", rig, all, [](const Frame& f) { return f.frame >= 30; });
  evaluate("unseen locations (checkerboard: every third held out)", rig, all, [](const Frame& f) { return f.location % 3 == 0; });
}

}  // namespace
}  // namespace trifuse::geometry
