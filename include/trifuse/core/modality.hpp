// The three sensing modalities of the head and a small set type over them, used by estimators to
// declare what they need (Estimator::required) and by observations to say what they carry.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace trifuse {

/// One sensing modality of the follower's head.
enum class Modality : std::uint8_t {
  kCamera = 1,    ///< binocular camera (stereo pair)
  kAcoustic = 2,  ///< the ultrasonic rangers
  kPressure = 4,  ///< the pressure-port array
};

/// Lower-case name of a modality: "camera", "acoustic", "pressure".
const char* to_string(Modality m);
/// Parses a modality name; std::nullopt when the name is unknown.
std::optional<Modality> parse_modality(const std::string& name);

/// A set of modalities (a bit set).
class Modalities {
 public:
  constexpr Modalities() = default;
  constexpr Modalities(Modality m) : bits_(static_cast<std::uint8_t>(m)) {}  // NOLINT: implicit by design
  constexpr Modalities operator|(Modalities o) const { return Modalities(bits_ | o.bits_); }
  constexpr Modalities& operator|=(Modalities o) { bits_ |= o.bits_; return *this; }
  /// The modalities in both sets.
  constexpr Modalities operator&(Modalities o) const { return Modalities(static_cast<std::uint8_t>(bits_ & o.bits_)); }
  constexpr bool contains(Modality m) const { return (bits_ & static_cast<std::uint8_t>(m)) != 0; }
  /// True when every modality of `o` is also in this set.
  constexpr bool contains_all(Modalities o) const { return (bits_ & o.bits_) == o.bits_; }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr bool operator==(Modalities o) const { return bits_ == o.bits_; }
  constexpr bool operator!=(Modalities o) const { return bits_ != o.bits_; }
  /// "camera+acoustic", or "none".
  std::string to_string() const;
  static constexpr Modalities all() {
    return Modalities(static_cast<std::uint8_t>(7));
  }

 private:
  constexpr explicit Modalities(std::uint8_t bits) : bits_(bits) {}
  std::uint8_t bits_ = 0;
};

constexpr Modalities operator|(Modality a, Modality b) { return Modalities(a) | Modalities(b); }

}  // namespace trifuse
