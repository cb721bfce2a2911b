#include "learned/augmentation.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "trifuse/core/splitmix.hpp"

namespace trifuse::learned {

namespace {

double uniform_pm(std::mt19937_64& rng, double half_width) {
  return std::uniform_real_distribution<double>(-half_width, half_width)(rng);
}

// 3x3 box blur of one channel (edges replicate).
void box_blur(float* c, int n) {
  std::vector<float> src(c, c + static_cast<std::size_t>(n) * n);
  const auto at = [&](int y, int x) { return src[static_cast<std::size_t>(std::clamp(y, 0, n - 1)) * n + std::clamp(x, 0, n - 1)]; };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      float s = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) s += at(y + dy, x + dx);
      c[static_cast<std::size_t>(y) * n + x] = s / 9.0f;
    }
}

// The RGB channels of one sample's image.
void augment_rgb(float* rgb, int n, const AugmentOptions& o, std::mt19937_64& rng) {
  const std::size_t count = 3 * static_cast<std::size_t>(n) * n;
  double mean = 0;
  for (std::size_t k = 0; k < count; ++k) mean += rgb[k];
  mean /= static_cast<double>(count);
  const double gain = 1.0 + uniform_pm(rng, o.brightness);
  const double contrast = 1.0 + uniform_pm(rng, o.contrast);
  const double haze = o.turbidity > 0 ? std::uniform_real_distribution<double>(0.0, o.turbidity)(rng) : 0.0;
  const bool blur = o.blur_probability > 0 && std::bernoulli_distribution(o.blur_probability)(rng);
  std::normal_distribution<double> noise(0.0, o.image_noise_sd > 0 ? o.image_noise_sd : 1.0);
  for (std::size_t k = 0; k < count; ++k) {
    double v = gain * (mean + contrast * (rgb[k] - mean));
    v = (1.0 - haze) * v + haze * mean;
    if (o.image_noise_sd > 0) v += noise(rng);
    rgb[k] = static_cast<float>(std::clamp(v, 0.0, 1.0));
  }
  if (blur)
    for (int ch = 0; ch < 3; ++ch) box_blur(rgb + static_cast<std::size_t>(ch) * n * n, n);
}

// Rebuilds sample `i`'s heatmap (and range features) from its perturbed ranges: each reading
// jittered, replaced by a spurious echo or dropped, as the options say.
void perturb_ranges(BatchBuffers& b, std::size_t slot, std::size_t i, const SampleCache& cache,
                    const SamplePreprocessor& pre, const AugmentOptions& o, std::mt19937_64& rng) {
  const std::vector<float> used = cache.ranges_used(i);
  Eigen::VectorXd r(static_cast<Eigen::Index>(used.size()));
  std::normal_distribution<double> noise(0.0, o.range_jitter_m > 0 ? o.range_jitter_m : 1.0);
  std::bernoulli_distribution outlier(o.range_outlier_probability), dropout(o.range_dropout_probability);
  const auto& oafm = pre.config().oafm;
  std::uniform_real_distribution<double> spurious(oafm.lower_m, oafm.upper_m);
  for (std::size_t j = 0; j < used.size(); ++j) {
    double v = used[j];  // NaN stays NaN under jitter
    if (o.range_jitter_m > 0) v += noise(rng);
    if (o.range_outlier_probability > 0 && outlier(rng)) v = spurious(rng);
    if (o.range_dropout_probability > 0 && dropout(rng)) v = std::nan("");
    r[static_cast<Eigen::Index>(j)] = v;
  }
  PreprocessedSample s;
  pre.preprocess_ranges(r, s);
  const SampleLayout& l = cache.layout();
  if (l.heatmap_bytes && l.rgb_bytes) {
    float* h = b.image.data() + slot * cache.image_floats() + l.rgb_bytes;
    for (std::size_t k = 0; k < l.heatmap_bytes; ++k) h[k] = s.heatmap[k] / 255.0f;
  }
  std::copy(s.ranges.begin(), s.ranges.end(), b.ranges.begin() + static_cast<std::ptrdiff_t>(slot * l.range_values));
}

}  // namespace

void augment_batch(BatchBuffers& b, const SampleCache& cache, const SamplePreprocessor& pre,
                   const AugmentOptions& o, std::uint64_t seed) {
  if (!o.any()) return;
  const SampleLayout& l = cache.layout();
  const double scale_pa = pre.config().input.pressure_scale_pa;
  for (std::size_t slot = 0; slot < b.size; ++slot) {
    std::mt19937_64 rng(splitmix64(seed ^ splitmix64(b.indices[slot] + 1)));
    if (l.rgb_bytes) augment_rgb(b.image.data() + slot * cache.image_floats(), l.size_px, o, rng);
    if (o.ranges() && (l.heatmap_bytes || l.range_values)) perturb_ranges(b, slot, b.indices[slot], cache, pre, o, rng);
    if (o.pressure_noise_pa > 0 && l.pressure_values) {
      std::normal_distribution<double> noise(0.0, o.pressure_noise_pa / scale_pa);
      float* p = b.pressure.data() + slot * l.pressure_values;
      for (std::size_t k = 0; k < l.pressure_values; ++k) p[k] += static_cast<float>(noise(rng));
    }
  }
}

}  // namespace trifuse::learned
