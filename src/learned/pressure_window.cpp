#include "trifuse/learned/pressure_window.hpp"

#include <cmath>

#include "trifuse/core/error.hpp"

namespace trifuse::learned {

namespace {

std::string describe(int samples, double period_s) {
  return std::to_string(samples) + " columns every " + format_number(period_s) + " s";
}

/// Whole factor between a window period and a coarser one, or 0 when not whole.
int whole_factor(double coarse_s, double fine_s) {
  if (!(fine_s > 0)) return 0;
  const double k = coarse_s / fine_s;
  const double rounded = std::round(k);
  return rounded >= 1 && std::abs(k - rounded) < 1e-6 * rounded ? static_cast<int>(rounded) : 0;
}

}  // namespace

PressureWindowSpec::PressureWindowSpec(const InputConfig& input, double rig_rate_hz)
    : ports_(input.pressure_ports), samples_(input.pressure_samples), period_s_(input.pressure_period_s),
      native_period_s_(rig_rate_hz > 0 ? 1.0 / rig_rate_hz : 0.0), scale_pa_(input.pressure_scale_pa),
      native_per_column_(whole_factor(input.pressure_period_s, rig_rate_hz > 0 ? 1.0 / rig_rate_hz : 0.0)),
      reduction_(input.pressure_reduction) {
  if (reduction_ == PressureReduction::kAverage && native_per_column_ < 1)
    throw ConfigError({"input.pressure_reduction: average needs input.pressure_period_s (" +
                       format_number(period_s_) + " s) to be a whole number of the rig's sample periods (" +
                       format_number(native_period_s_) + " s)"});
}

PressureWindowRequest PressureWindowSpec::request() const {
  if (reduction_ == PressureReduction::kAverage) return {samples_ * native_per_column_, native_period_s_};
  return {samples_, period_s_};
}

void PressureWindowSpec::reduce(const PressureWindow& w, float* out) const {
  const PressureWindowRequest want = request();
  const int cols = static_cast<int>(w.p_rel_pa.cols());
  const std::string delivered = std::to_string(w.p_rel_pa.rows()) + " ports x " + describe(cols, w.period_s);
  const std::string expected = std::to_string(ports_) + " ports x " + describe(want.samples, want.period_s) +
                               (reduction_ == PressureReduction::kAverage ? " (averaged to " +
                                                                               describe(samples_, period_s_) + ")"
                                                                         : "");
  const int k = reduction_ == PressureReduction::kAverage
                    ? (whole_factor(want.period_s, w.period_s) == 1 ? native_per_column_ : 0)
                    : whole_factor(period_s_, w.period_s);
  if (w.p_rel_pa.rows() != ports_ || k < 1 || cols < samples_ * k)
    throw ModelError("pressure window mismatch: the network expects " + expected + ", got " + delivered);
  if (!w.p_rel_pa.allFinite()) throw ModelError("pressure window holds non-finite values");
  const double scale = 1.0 / scale_pa_;
  for (int port = 0; port < ports_; ++port) {
    for (int c = 0; c < samples_; ++c) {
      const int last = cols - 1 - (samples_ - 1 - c) * k;  // the column at this output's time
      double v = 0.0;
      if (reduction_ == PressureReduction::kAverage) {
        for (int i = 0; i < k; ++i) v += w.p_rel_pa(port, last - i);
        v /= k;
      } else {
        v = w.p_rel_pa(port, last);
      }
      out[port * samples_ + c] = static_cast<float>(v * scale);
    }
  }
}

}  // namespace trifuse::learned
