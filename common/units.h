// Angle units. Options and reports are in degrees, computations in radians.
#pragma once

#include <cmath>

namespace colmapx {

constexpr double DegToRad(double degrees) { return degrees * (M_PI / 180.0); }
constexpr double RadToDeg(double radians) { return radians * (180.0 / M_PI); }

}  // namespace colmapx
