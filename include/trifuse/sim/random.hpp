// Deterministic random streams for the simulator. Every draw comes from the config's one seed,
// split by case and by purpose, so that cases can run in parallel in any order and still give
// the same bytes. Box-Muller and the generator are our own: the bytes do not depend on the
// standard library's distributions.
#pragma once

#include <cmath>
#include <cstdint>

namespace trifuse::sim {

/// Purposes of the independent streams of one case.
enum class Stream : std::uint64_t {
  kCase = 1,      ///< per-case draws (off-grid position, offsets)
  kCamera = 2,
  kAcoustic = 3,
  kPressure = 4,
  kScene = 5,     ///< vibration, particles, bubbles
  kFaults = 6,
  kEnvironment = 7,
};

/// SplitMix64-seeded xoshiro256** generator.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  /// The stream for (seed, case index, purpose): independent of every other such triple.
  static Rng stream(std::uint64_t seed, std::uint64_t case_index, Stream purpose);

  std::uint64_t next_u64();
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal.
  double normal();
  double normal(double mean, double sd) { return mean + sd * normal(); }
  bool bernoulli(double p) { return uniform() < p; }

 private:
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// First-order Gauss-Markov process (AR(1) sampled at a fixed step): stationary sd `sigma`,
/// correlation time `tau_s`.
class GaussMarkov {
 public:
  GaussMarkov(double sigma, double tau_s, double dt_s);
  /// Starts from a draw of the stationary distribution.
  void start(Rng& rng) { x_ = sigma_ * rng.normal(); }
  double step(Rng& rng);
  double value() const { return x_; }

 private:
  double sigma_, phi_, innov_sd_;
  double x_ = 0.0;
};

}  // namespace trifuse::sim
