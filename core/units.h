#pragma once
// Unit conversions shared by every module: poses, limits and configs are written in degrees
// (docs/design.md §3), kinematics works in radians.
#include <numbers>

namespace handforge {

inline constexpr double kDeg = std::numbers::pi / 180.0;  // radians per degree

}  // namespace handforge
