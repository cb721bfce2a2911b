// The leader's action as the paper codes it: turn left, move straight, turn right, and the
// paper's scalar d (0, 0.5, 1) with its classification thresholds.
#pragma once

#include <optional>
#include <string>

namespace trifuse {

/// The leader's action (paper: d in {L, S, R}).
enum class Direction { kLeft = 0, kStraight = 1, kRight = 2 };

/// "L", "S" or "R".
const char* to_code(Direction d);
/// Parses "L", "S" or "R"; std::nullopt otherwise.
std::optional<Direction> parse_direction(const std::string& code);
/// The paper's scalar d: 0 (left), 0.5 (straight), 1 (right).
double direction_scalar(Direction d);
/// The paper's classification of a scalar d: <= 0.25 left, >= 0.75 right, else straight.
Direction classify_direction(double d);

}  // namespace trifuse
