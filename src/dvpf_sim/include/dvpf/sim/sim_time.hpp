// Simulation time: int64 nanoseconds since the start of a simulation. No wall clock is read
// anywhere in dvpf_sim; time only advances when a caller steps a simulator.
#pragma once

#include <cmath>
#include <cstdint>

namespace dvpf::sim {

inline constexpr std::int64_t kNanosPerSecond = 1'000'000'000;

/// Converts nanoseconds to seconds.
constexpr double to_seconds(std::int64_t t_ns) {
  return static_cast<double>(t_ns) / static_cast<double>(kNanosPerSecond);
}

/// Converts seconds to the nearest nanosecond. Precondition: |t_s| < 9.2e9 and finite.
inline std::int64_t to_nanos(double t_s) {
  return static_cast<std::int64_t>(std::llround(t_s * static_cast<double>(kNanosPerSecond)));
}

inline constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle onto [-pi, pi).
inline double wrap_angle(double angle_rad) {
  double a = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  a -= kPi;
  return a >= kPi ? a - 2.0 * kPi : a;
}

}  // namespace dvpf::sim
