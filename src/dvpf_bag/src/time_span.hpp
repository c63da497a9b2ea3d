// Arithmetic on int64 nanosecond stamps that cannot overflow: a bag from elsewhere (or a fuzzer)
// can hold any int64 timestamp, and a difference or sum of two of them is undefined behaviour
// when it overflows. Results saturate at the int64 limits instead.
#pragma once

#include <cstdint>
#include <limits>

namespace dvpf::bag {

/// later - earlier, saturated.
inline std::int64_t span_ns(std::int64_t later, std::int64_t earlier) {
  std::int64_t d = 0;
  if (__builtin_sub_overflow(later, earlier, &d)) {
    return later > earlier ? std::numeric_limits<std::int64_t>::max()
                           : std::numeric_limits<std::int64_t>::min();
  }
  return d;
}

/// a + b, saturated.
inline std::int64_t add_ns(std::int64_t a, std::int64_t b) {
  std::int64_t s = 0;
  if (__builtin_add_overflow(a, b, &s)) {
    return b > 0 ? std::numeric_limits<std::int64_t>::max()
                 : std::numeric_limits<std::int64_t>::min();
  }
  return s;
}

}  // namespace dvpf::bag
