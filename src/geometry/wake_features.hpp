// Features of a relative-pressure window for wake_fit, and the still-water detection test
// (private header of the geometry layer).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "trifuse/core/observation.hpp"
#include "trifuse/geometry/wake_fit.hpp"

namespace trifuse::geometry::wake {

/// Per-port summaries of one window.
struct WindowFeatures {
  Eigen::VectorXd mean_pa;   ///< mean of each port's relative pressure over the window
  Eigen::VectorXd fluct_pa;  ///< RMS of consecutive differences / sqrt 2 (blind to slow drift)
  /// Variance of each port's relative pressure about its window mean: the slow turbulence of a
  /// weak, spread wake, which the consecutive differences of fluct_pa barely see.
  Eigen::VectorXd var_pa2;
  double mean_of_ports_pa() const { return mean_pa.mean(); }
  double fluct2_of_ports_pa2() const { return fluct_pa.array().square().mean(); }
  double var_of_ports_pa2() const { return var_pa2.mean(); }
};

/// Computes the features, or returns why the window cannot be used (wrong size, too short,
/// NaN or infinite samples, a bad period, a saturated or stuck port: o.max_plausible_pa,
/// o.stuck_run_samples). An empty string means `out` is filled.
std::string window_features(const PressureWindow& window, std::size_t port_count, const WakeFitOptions& o,
                            WindowFeatures& out);

/// Why a port of the window is broken ("port 4 is stuck ..."), or empty when every port is live.
std::string broken_port(const Eigen::MatrixXd& p_rel_pa, const WakeFitOptions& o);

/// The detection statistic: squared one-sided z-scores of the ports' average mean (a wake only
/// raises the load on ports facing it), of their average squared fluctuation and, with
/// `with_variance`, of their average window variance, against the still-water noise. In still
/// water about a mixture of chi-squares with 0 to detection_components() degrees of freedom.
double detection_statistic(const WindowFeatures& f, const WakeNoise& noise, bool with_variance);
/// The z-scores the statistic sums: 2, or 3 with the variance.
inline int detection_components(bool with_variance) { return with_variance ? 3 : 2; }

/// The threshold on detection_statistic whose still-water false-alarm probability is `alpha`,
/// for `components` independent one-sided standard normal z-scores: the statistic exceeds t with
/// probability sum over k of C(m, k) / 2^m P(chi2_k > t) (for m = 2:
/// 0.25 exp(-t/2) + 0.5 erfc(sqrt(t/2))).
double detection_threshold(double alpha, int components = 2);
/// The threshold the options' detection test uses: their false-alarm rate, 2 or 3 terms.
inline double detection_threshold(const WakeFitOptions& o) {
  return detection_threshold(o.detection_false_alarm, detection_components(o.detection_variance));
}
/// The same at calibration_false_alarm: the threshold that picks fit()'s training windows.
inline double calibration_threshold(const WakeFitOptions& o) {
  return detection_threshold(o.calibration_false_alarm, detection_components(o.detection_variance));
}
/// P(chi-square with k degrees of freedom > t), for k >= 1 (closed forms for integer k).
double chi2_survival(double t, int k);

/// The upper median of `v` (the element at index size / 2 once sorted); 0 when empty.
double median(std::vector<double> v);

/// Still-water noise from the features of many windows, most of which carry no wake: medians
/// and median absolute deviations, so that the minority of wake windows does not move them.
/// Throws std::invalid_argument for fewer than 8 windows.
WakeNoise robust_noise(const std::vector<WindowFeatures>& windows);

}  // namespace trifuse::geometry::wake
