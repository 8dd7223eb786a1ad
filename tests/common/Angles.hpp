#pragma once
/// @file Angles.hpp
/// Angle constants shared by the tests: one definition, so test files can share a unity-build translation
/// unit.

#include <numbers>

namespace tread::test {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDeg = std::numbers::pi / 180.0;  ///< radians per degree

}  // namespace tread::test
