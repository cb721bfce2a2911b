// SplitMix64: the one way trifuse derives independent, well-mixed 64-bit seeds from a config seed
// and indices (epoch, sample, case), so that every random draw is a pure function of the config.
#pragma once

#include <cstdint>

namespace trifuse {

/// The SplitMix64 finalizer of `z`: a well-mixed 64-bit value, the same on every platform.
constexpr std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace trifuse
