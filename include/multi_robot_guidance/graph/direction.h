#pragma once
// Directions of motion: 16 bins as the authors' code used them.
// bin = floor(((theta + pi/16) mod 2pi) * 16 / 2pi), theta = atan2(dy, dx) in the world frame;
// bin 0 is +x, counter-clockwise; a bin stands for its centre angle k * pi / 8.
#include <cmath>

#include "multi_robot_guidance/util/numbers.h"

namespace mrg {

using DirectionBin = int;
constexpr int kNumDirections = 16;

// Angle in [0, 2pi).
inline double normalizeAngle(double a) {
  a = std::fmod(a, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a;
}

// |a - b| folded into [0, pi].
inline double absAngleDiff(double a, double b) {
  double d = std::fabs(normalizeAngle(a) - normalizeAngle(b));
  return d > kPi ? 2.0 * kPi - d : d;
}

inline DirectionBin discretizeAngle(double theta) {
  int bin = static_cast<int>(std::floor(normalizeAngle(theta + kPi / kNumDirections) *
                                        kNumDirections / (2.0 * kPi)));
  return bin >= kNumDirections ? bin - kNumDirections : bin;
}

inline double binCenterAngle(DirectionBin bin) { return bin * 2.0 * kPi / kNumDirections; }

}  // namespace mrg
