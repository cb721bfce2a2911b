#include "trifuse/sim/random.hpp"

namespace trifuse::sim {

namespace {
std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

Rng::Rng(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& s : s_) s = splitmix64(x);
}

Rng Rng::stream(std::uint64_t seed, std::uint64_t case_index, Stream purpose) {
  std::uint64_t x = seed;
  std::uint64_t a = splitmix64(x);
  x = a ^ (case_index * 0xD1B54A32D192ED03ull);
  std::uint64_t b = splitmix64(x);
  x = b ^ (static_cast<std::uint64_t>(purpose) * 0xABC98388FB8FAC03ull);
  return Rng(splitmix64(x));
}

std::uint64_t Rng::next_u64() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = uniform();
  while (u1 <= 1e-300) u1 = uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * M_PI * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

GaussMarkov::GaussMarkov(double sigma, double tau_s, double dt_s)
    : sigma_(sigma), phi_(tau_s > 0 ? std::exp(-dt_s / tau_s) : 0.0), innov_sd_(sigma * std::sqrt(1.0 - phi_ * phi_)) {}

double GaussMarkov::step(Rng& rng) {
  x_ = phi_ * x_ + innov_sd_ * rng.normal();
  return x_;
}

}  // namespace trifuse::sim
