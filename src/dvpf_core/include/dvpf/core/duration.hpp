// Time spans: int64 nanoseconds (std::chrono::nanoseconds as the typed duration) and the one
// seconds <-> nanoseconds conversion of the workspace. Seconds round to the nearest nanosecond
// (std::llround: halves away from zero), never truncate: 0.1 s is 100000000 ns although
// 0.1 * 1e9 is 99999999.99999999 in binary.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace dvpf::core {

inline constexpr std::int64_t kNanosPerSecond = 1'000'000'000;

/// The largest |seconds| to_nanos accepts: 9.2e9 s (about 291 years), inside int64 ns
/// (9.22e9 s).
inline constexpr double kMaxDurationSeconds = 9.2e9;

/// Nanoseconds to seconds.
constexpr double to_seconds(std::int64_t t_ns) {
  return static_cast<double>(t_ns) / static_cast<double>(kNanosPerSecond);
}

/// Seconds to the nearest nanosecond. Throws std::out_of_range naming the value when it is not
/// finite or |t_s| > kMaxDurationSeconds.
inline std::int64_t to_nanos(double t_s) {
  if (!(std::abs(t_s) <= kMaxDurationSeconds)) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "to_nanos: %.17g s is not a finite duration within +-9.2e9 s",
                  t_s);
    throw std::out_of_range(buf);
  }
  return static_cast<std::int64_t>(std::llround(t_s * static_cast<double>(kNanosPerSecond)));
}

/// to_nanos as a typed duration.
inline std::chrono::nanoseconds to_duration(double t_s) {
  return std::chrono::nanoseconds(to_nanos(t_s));
}

}  // namespace dvpf::core
