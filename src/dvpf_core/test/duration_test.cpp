#include "dvpf/core/duration.hpp"

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace dvpf::core {
namespace {

// Tests that seconds round to the nearest nanosecond (truncation would give 99999999 for
// 0.1 s), halves away from zero, negative values symmetric.
TEST(Duration, RoundsToNearestNanosecond) {
  EXPECT_EQ(to_nanos(0.0), 0);
  EXPECT_EQ(to_nanos(0.1), 100'000'000);
  EXPECT_EQ(to_nanos(1.0 / 16.0), 62'500'000);
  EXPECT_EQ(to_nanos(1.0 / 3.0), 333'333'333);
  EXPECT_EQ(to_nanos(2.0 / 3.0), 666'666'667);
  EXPECT_EQ(to_nanos(1.5e-9), 2);
  EXPECT_EQ(to_nanos(-1.5e-9), -2);
  EXPECT_EQ(to_nanos(-0.1), -100'000'000);
  EXPECT_EQ(to_nanos(-2.0 / 3.0), -666'666'667);
  EXPECT_EQ(to_duration(0.25).count(), 250'000'000);
  EXPECT_DOUBLE_EQ(to_seconds(1'500'000'000), 1.5);
  EXPECT_DOUBLE_EQ(to_seconds(-62'500'000), -0.0625);
}

// Tests the range: +-9.2e9 s converts, anything beyond (or not finite) is an error naming
// the value.
TEST(Duration, RefusesValuesOutsideTheNanosecondRange) {
  EXPECT_EQ(to_nanos(kMaxDurationSeconds), 9'200'000'000'000'000'000);
  EXPECT_EQ(to_nanos(-kMaxDurationSeconds), -9'200'000'000'000'000'000);
  for (const double bad :
       {9.3e9, -9.3e9, 1e300, std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    try {
      (void)to_nanos(bad);
      ADD_FAILURE() << bad;
    } catch (const std::out_of_range& e) {
      EXPECT_NE(std::string(e.what()).find("not a finite duration within +-9.2e9 s"),
                std::string::npos)
          << e.what();
    }
  }
  try {
    (void)to_nanos(1e10);
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("10000000000 s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dvpf::core
