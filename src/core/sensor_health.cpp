#include "trifuse/core/sensor_health.hpp"

#include <cmath>

namespace trifuse {

std::string pressure_port_fault(const Eigen::MatrixXd& p, double max_plausible_pa, int stuck_run_samples) {
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    if (p.cols() == 0) break;
    const double peak = p.row(i).cwiseAbs().maxCoeff();
    if (peak > max_plausible_pa)
      return "pressure port " + std::to_string(i) + " reads " + std::to_string(static_cast<long>(peak)) +
             " Pa: saturated or broken";
    if (stuck_run_samples >= 2 && p.cols() >= stuck_run_samples) {
      const double last = p(i, p.cols() - 1);
      bool stuck = true;
      for (Eigen::Index c = p.cols() - stuck_run_samples; c < p.cols() && stuck; ++c) stuck = p(i, c) == last;
      if (stuck)
        return "pressure port " + std::to_string(i) + " is stuck (its last " + std::to_string(stuck_run_samples) +
               " samples are identical)";
    }
  }
  return {};
}

std::string black_image_fault(const cv::Mat& image, double black_level) {
  if (image.empty()) return "camera image is empty";
  const cv::Scalar m = cv::mean(image);
  for (int c = 0; c < image.channels() && c < 4; ++c)
    if (m[c] >= black_level) return {};
  return "camera image is black (mean below " + std::to_string(black_level) + ")";
}

std::string frozen_image_fault(const cv::Mat& image, const cv::Mat& previous) {
  if (image.empty() || previous.empty() || image.size() != previous.size() || image.type() != previous.type()) return {};
  if (cv::norm(image, previous, cv::NORM_INF) == 0.0) return "camera image is frozen (identical to the previous frame)";
  return {};
}

}  // namespace trifuse
