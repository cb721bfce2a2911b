#include "trifuse/data/case_reader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgcodecs.hpp>

#include "case_files.hpp"
#include "layout.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse::data {

namespace {
constexpr double kTimeTolerance_s = 1e-9;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double wrap_pi(double a) {
  const double two_pi = 2.0 * M_PI;
  a = std::fmod(a + M_PI, two_pi);
  if (a < 0) a += two_pi;
  return a - M_PI;
}
}  // namespace

CaseReader::CaseReader(const std::string& dataset_dir, const std::string& case_id, const SensorRig& rig)
    : dir_(layout::case_dir(dataset_dir, case_id)),
      port_count_(rig.pressure_ports.size()),
      ranger_count_(rig.rangers.size()) {
  auto data = detail::load_case(dataset_dir, case_id, rig,
                                [](const DataProblem& p) { throw DataError(p.to_string()); });
  header_ = std::move(data.header);
  frames_ = std::move(data.frames);
  acoustic_ = std::move(data.acoustic);
  pressure_ = std::move(data.pressure);
  truth_ = std::move(data.truth);
  pings_by_sensor_.resize(ranger_count_);
  for (std::size_t i = 0; i < acoustic_.size(); ++i)
    pings_by_sensor_[static_cast<std::size_t>(acoustic_[i].sensor)].push_back(i);
  baseline_pa_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(port_count_));
  for (const auto& row : pressure_)
    if (row.still) {
      baseline_pa_ += row.p_abs_pa;
      ++still_rows_;
    }
  if (still_rows_ > 0) baseline_pa_ /= static_cast<double>(still_rows_);
}

double CaseReader::frame_time_s(std::size_t frame) const {
  if (frame >= frames_.size())
    throw DataError(dir_ + ": frame " + std::to_string(frame) + " out of range (" + std::to_string(frames_.size()) +
                    " frames)");
  return frames_[frame].t_s;
}

Eigen::VectorXd CaseReader::baseline_pa() const {
  if (still_rows_ == 0)
    throw DataError(layout::join(dir_, layout::kPressureCsv) + ": no still-water rows, so no baseline");
  return baseline_pa_;
}

GroundTruth CaseReader::truth_at(double t_s) const {
  if (truth_.empty()) return header_.truth;
  if (t_s <= truth_.front().t_s) return truth_.front().truth;
  if (t_s >= truth_.back().t_s) return truth_.back().truth;
  // First row after t_s; the one before it is at or before t_s.
  const auto it = std::upper_bound(truth_.begin(), truth_.end(), t_s,
                                   [](double t, const TruthRow& r) { return t < r.t_s; });
  const TruthRow& b = *it;
  const TruthRow& a = *(it - 1);
  const double span = b.t_s - a.t_s;
  const double w = span > 0 ? (t_s - a.t_s) / span : 0.0;
  GroundTruth g;
  g.x_m = a.truth.x_m + w * (b.truth.x_m - a.truth.x_m);
  g.y_m = a.truth.y_m + w * (b.truth.y_m - a.truth.y_m);
  g.heading_rad = wrap_pi(a.truth.heading_rad + w * wrap_pi(b.truth.heading_rad - a.truth.heading_rad));
  g.direction = a.truth.direction;
  return g;
}

StereoImages CaseReader::load_images(std::size_t frame) const {
  frame_time_s(frame);  // range check
  StereoImages s;
  const std::string left = layout::join(dir_, frames_[frame].left);
  const std::string right = layout::join(dir_, frames_[frame].right);
  s.left = cv::imread(left, cv::IMREAD_COLOR);
  if (s.left.empty()) throw DataError(left + ": cannot read image (frame " + std::to_string(frame) + ")");
  s.right = cv::imread(right, cv::IMREAD_COLOR);
  if (s.right.empty()) throw DataError(right + ": cannot read image (frame " + std::to_string(frame) + ")");
  return s;
}

Observation CaseReader::observation(std::size_t frame, const ObservationOptions& options) const {
  const double t = frame_time_s(frame);
  Observation obs;
  obs.t_s = t;
  obs.source = header_.id;
  if (options.camera && options.load_images) obs.stereo = load_images(frame);

  if (options.acoustic && ranger_count_ > 0) {
    const auto rangers = static_cast<Eigen::Index>(ranger_count_);
    const int history = options.range_history_pings;
    RangeReadings r;
    r.range_m = Eigen::VectorXd::Constant(rangers, kNaN);
    r.age_s = Eigen::VectorXd::Constant(rangers, kNaN);
    if (history > 0) {
      r.previous_range_m = Eigen::MatrixXd::Constant(rangers, history, kNaN);
      r.previous_age_s = Eigen::MatrixXd::Constant(rangers, history, kNaN);
    }
    bool any = false;
    for (std::size_t k = 0; k < ranger_count_; ++k) {
      const auto& pings = pings_by_sensor_[k];
      // Latest ping at or before t, then the ones before it, while fresh.
      const auto it = std::upper_bound(pings.begin(), pings.end(), t + kTimeTolerance_s,
                                       [this](double tt, std::size_t i) { return tt < acoustic_[i].t_s; });
      const auto n = static_cast<int>(it - pings.begin());
      for (int j = 0; j <= history && j < n; ++j) {
        const RangeRow& ping = acoustic_[*(it - 1 - j)];
        const double age = std::max(0.0, t - ping.t_s);
        if (age > options.max_range_age_s + kTimeTolerance_s) break;
        const auto row = static_cast<Eigen::Index>(k);
        if (j == 0) {
          r.range_m[row] = ping.range_m;
          r.age_s[row] = age;
          any = true;
        } else {
          r.previous_range_m(row, j - 1) = ping.range_m;
          r.previous_age_s(row, j - 1) = age;
        }
      }
    }
    if (any) obs.ranges = std::move(r);
  }

  if (options.pressure && port_count_ > 0 && still_rows_ > 0 && !pressure_.empty()) {
    const int n = options.pressure_window_samples;
    const double period = options.pressure_period_s;
    const double t_start = t - (n - 1) * period;
    if (t_start + kTimeTolerance_s >= pressure_.front().t_s) {
      PressureWindow w;
      w.period_s = period;
      w.t_end_s = t;
      w.p_rel_pa.resize(static_cast<Eigen::Index>(port_count_), n);
      auto it = pressure_.begin();
      for (int c = 0; c < n; ++c) {
        const double tc = t - (n - 1 - c) * period;
        // Columns ascend in time, so the search can start where the previous one ended.
        it = std::upper_bound(it, pressure_.end(), tc + kTimeTolerance_s,
                              [](double tt, const PressureRow& row) { return tt < row.t_s; });
        const PressureRow& row = *(it - 1);  // exists: tc >= first sample time
        w.p_rel_pa.col(c) = row.p_abs_pa - baseline_pa_;
      }
      obs.pressure = std::move(w);
    }
  }
  return obs;
}

}  // namespace trifuse::data
