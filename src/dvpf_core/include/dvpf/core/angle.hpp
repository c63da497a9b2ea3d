// Angles: the one pi and the one wrap onto [-pi, pi) of the workspace (dvpf_sim, the planner,
// the codecs and the tools use these; there is no other copy).
#pragma once

#include <cmath>

namespace dvpf::core {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;

/// Wraps an angle onto [-pi, pi).
inline double wrap_angle(double angle_rad) {
  double a = std::fmod(angle_rad + kPi, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  a -= kPi;
  // fmod (or the += above) can round up to exactly +pi; keep the half-open interval.
  return a >= kPi ? -kPi : a;
}

}  // namespace dvpf::core
