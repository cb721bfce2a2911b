#include "persistent_error.hpp"

#include <algorithm>
#include <map>
#include <string>

#include <Eigen/Cholesky>

namespace trifuse::fusion {

namespace {

// Sums of one sequence's whitened errors.
struct SequenceSums {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double sum_sq = 0.0;
  long n = 0;
};

}  // namespace

double persistent_error_fraction(Estimator& e, const LabelledSource& train, std::size_t frames_per_sequence) {
  std::map<std::string, SequenceSums> sequences;
  std::string current;
  bool started = false;
  std::size_t seen = 0;  // frames of the current sequence so far
  train.for_each([&](const Observation& obs, const GroundTruth& truth) {
    if (!started || obs.source != current) {
      e.reset();
      current = obs.source;
      started = true;
      seen = 0;
    }
    if (frames_per_sequence > 0 && seen++ >= frames_per_sequence) return;
    const Estimate est = e.estimate(obs);
    if (!est.valid || !is_finite_spd(est.covariance_m2)) return;
    const Eigen::LLT<Eigen::Matrix2d> llt(est.covariance_m2);
    if (llt.info() != Eigen::Success) return;
    const Eigen::Vector2d n = llt.matrixL().solve(est.position_world_m - Eigen::Vector2d(truth.x_m, truth.y_m));
    SequenceSums& s = sequences[obs.source];
    s.sum += n;
    s.sum_sq += n.squaredNorm();
    ++s.n;
  });
  e.reset();
  // E[between] = N sigma_b^2 + C sigma_w^2 (sums of squared norms, both axes).
  double within = 0.0, between = 0.0;
  long frames = 0, count = 0;
  for (const auto& [source, s] : sequences) {
    const double mean_sq = (s.sum / static_cast<double>(s.n)).squaredNorm();
    within += s.sum_sq - static_cast<double>(s.n) * mean_sq;
    between += static_cast<double>(s.n) * mean_sq;
    frames += s.n;
    ++count;
  }
  if (count < 2 || frames - count < 1) return 0.0;
  const double s2w = std::max(0.0, within) / static_cast<double>(frames - count);
  const double s2b = std::max(0.0, (between - static_cast<double>(count) * s2w) / static_cast<double>(frames));
  if (!(s2b + s2w > 0)) return 0.0;
  return std::clamp(s2b / (s2b + s2w), 0.0, 0.9);
}

}  // namespace trifuse::fusion
