#include "persistent_error.hpp"

#include <algorithm>
#include <string>

#include <Eigen/Cholesky>

namespace trifuse::fusion {

std::vector<RecordedSequence> record_sequences(Estimator& e, const LabelledSource& train,
                                               std::size_t frames_per_sequence) {
  std::vector<RecordedSequence> out;
  std::string current;
  bool started = false;
  train.for_each([&](const Observation& obs, const GroundTruth& truth) {
    if (!started || obs.source != current) {
      e.reset();
      current = obs.source;
      started = true;
      out.emplace_back();
    }
    if (frames_per_sequence > 0 && out.back().size() >= frames_per_sequence) return;
    out.back().push_back({obs.t_s, obs.available(), e.estimate(obs), Eigen::Vector2d(truth.x_m, truth.y_m)});
  });
  e.reset();
  return out;
}

double persistent_error_fraction(const std::vector<RecordedSequence>& sequences, std::size_t frames_per_sequence) {
  // E[between] = N sigma_b^2 + C sigma_w^2 (sums of squared norms, both axes).
  double within = 0.0, between = 0.0;
  long frames = 0, count = 0;
  for (const auto& seq : sequences) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double sum_sq = 0.0;
    long n = 0;
    for (std::size_t k = 0; k < seq.size() && (frames_per_sequence == 0 || k < frames_per_sequence); ++k) {
      const Estimate& est = seq[k].estimate;
      if (!est.valid || !is_finite_spd(est.covariance_m2)) continue;
      const Eigen::LLT<Eigen::Matrix2d> llt(est.covariance_m2);
      if (llt.info() != Eigen::Success) continue;
      const Eigen::Vector2d w = llt.matrixL().solve(est.position_world_m - seq[k].truth_m);
      sum += w;
      sum_sq += w.squaredNorm();
      ++n;
    }
    if (n == 0) continue;
    const double mean_sq = (sum / static_cast<double>(n)).squaredNorm();
    within += sum_sq - static_cast<double>(n) * mean_sq;
    between += static_cast<double>(n) * mean_sq;
    frames += n;
    ++count;
  }
  if (count < 2 || frames - count < 1) return 0.0;
  const double s2w = std::max(0.0, within) / static_cast<double>(frames - count);
  const double s2b = std::max(0.0, (between - static_cast<double>(count) * s2w) / static_cast<double>(frames));
  if (!(s2b + s2w > 0)) return 0.0;
  return std::clamp(s2b / (s2b + s2w), 0.0, 0.9);
}

double persistent_error_fraction(Estimator& e, const LabelledSource& train, std::size_t frames_per_sequence) {
  return persistent_error_fraction(record_sequences(e, train, frames_per_sequence));
}

}  // namespace trifuse::fusion
