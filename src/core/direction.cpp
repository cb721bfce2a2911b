#include "trifuse/core/direction.hpp"

namespace trifuse {

const char* to_code(Direction d) {
  switch (d) {
    case Direction::kLeft: return "L";
    case Direction::kStraight: return "S";
    case Direction::kRight: return "R";
  }
  return "?";
}

std::optional<Direction> parse_direction(const std::string& code) {
  if (code == "L") return Direction::kLeft;
  if (code == "S") return Direction::kStraight;
  if (code == "R") return Direction::kRight;
  return std::nullopt;
}

double direction_scalar(Direction d) {
  switch (d) {
    case Direction::kLeft: return 0.0;
    case Direction::kStraight: return 0.5;
    case Direction::kRight: return 1.0;
  }
  return 0.5;
}

Direction classify_direction(double d) {
  if (d <= 0.25) return Direction::kLeft;
  if (d >= 0.75) return Direction::kRight;
  return Direction::kStraight;
}

}  // namespace trifuse
