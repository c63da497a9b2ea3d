#include "dvpf/vehicle_link/geofence.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dvpf::vehicle_link {
namespace {

GeofenceParams box() {
  GeofenceParams p;
  p.min_m = {-1.0, -2.0, 0.0};
  p.max_m = {1.0, 2.0, 1.5};
  p.approach_time_s = 0.5;
  p.breach_tolerance_m = 0.05;
  return p;
}

// Tests that far from every face a command passes unchanged and nothing is counted.
TEST(GeofenceTest, InsideFarFromTheFaceNothingChanges) {
  Geofence f(box());
  const Command c{0.8, -0.7, 0.5, 1.2};
  EXPECT_EQ(f.apply(c, {0.0, 0.0, 0.5}), c);
  EXPECT_EQ(f.limited_steps(), 0U);
  EXPECT_EQ(f.events(), 0U);
  EXPECT_FALSE(f.limiting());
}

// Tests the rule near a face: the outward component is at most distance / approach time, the
// other axes, inward motion and the yaw rate are untouched; on the face the outward part is 0.
TEST(GeofenceTest, OutwardSpeedShrinksWithTheDistanceLeft) {
  Geofence f(box());
  // 0.2 m below the ceiling: at most 0.4 m/s up.
  Command out = f.apply({0.3, 0.2, 1.0, 0.7}, {0.0, 0.0, 1.3});
  EXPECT_NEAR(out.vz_mps, 0.4, 1e-12);
  EXPECT_EQ(out.vx_mps, 0.3);
  EXPECT_EQ(out.vy_mps, 0.2);
  EXPECT_EQ(out.yaw_rate_radps, 0.7);
  EXPECT_TRUE(f.limiting());
  // Down (inwards) at full speed is allowed there.
  out = f.apply({0.0, 0.0, -1.0, 0.0}, {0.0, 0.0, 1.3});
  EXPECT_EQ(out.vz_mps, -1.0);
  EXPECT_FALSE(f.limiting());
  // On the -x face: no further -x, +x and motion along the face are free.
  out = f.apply({-0.5, 0.9, 0.0, 0.0}, {-1.0, 0.0, 0.5});
  EXPECT_EQ(out.vx_mps, 0.0);
  EXPECT_EQ(out.vy_mps, 0.9);
  EXPECT_EQ(f.apply({0.5, 0.0, 0.0, 0.0}, {-1.0, 0.0, 0.5}).vx_mps, 0.5);
  EXPECT_EQ(f.breaches(), 0U);  // on the face is not beyond it
}

// Tests that beyond a face the command is turned back inwards in proportion to the overshoot,
// whatever was asked, and that entering the region beyond the tolerance counts one breach.
TEST(GeofenceTest, BeyondTheFaceTheVehicleIsSentBack) {
  Geofence f(box());
  Command out = f.apply({0.0, 2.0, 0.0, 0.0}, {0.0, 2.5, 0.5});  // 0.5 m beyond +y
  EXPECT_NEAR(out.vy_mps, -1.0, 1e-12);
  EXPECT_EQ(f.breaches(), 1U);
  out = f.apply({0.0, 0.0, 0.0, 0.0}, {0.0, 2.25, 0.5});  // a zero command too
  EXPECT_NEAR(out.vy_mps, -0.5, 1e-12);
  EXPECT_EQ(f.breaches(), 1U);  // still the same breach
  // A faster inward command stays as it is.
  EXPECT_EQ(f.apply({0.0, -1.5, 0.0, 0.0}, {0.0, 2.25, 0.5}).vy_mps, -1.5);
  // Back inside, then out again: a second breach. Within the tolerance: none.
  f.apply({0.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.5});
  f.apply({0.0, 0.0, 0.0, 0.0}, {0.0, 2.04, 0.5});
  EXPECT_EQ(f.breaches(), 1U);
  f.apply({0.0, 0.0, 0.0, 0.0}, {0.0, 2.06, 0.5});
  EXPECT_EQ(f.breaches(), 2U);
  EXPECT_FALSE(f.contains({0.0, 2.06, 0.5}));
  EXPECT_TRUE(f.contains({0.0, 2.04, 0.5}));
}

// Tests events: a run of limited set points is one event, a new run another.
TEST(GeofenceTest, ARunOfLimitedSetPointsIsOneEvent) {
  Geofence f(box());
  for (int i = 0; i < 5; ++i) f.apply({0.0, 0.0, 1.0, 0.0}, {0.0, 0.0, 1.45});
  EXPECT_EQ(f.limited_steps(), 5U);
  EXPECT_EQ(f.events(), 1U);
  f.apply({0.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 1.45});
  f.apply({0.0, 0.0, 1.0, 0.0}, {0.0, 0.0, 1.45});
  EXPECT_EQ(f.events(), 2U);
  EXPECT_EQ(f.limited_steps(), 6U);
}

// Tests a simple closed loop: a vehicle that integrates the fenced velocity (a first-order
// approach, 2 ms steps) commanded straight up at 1 m/s for 10 s ends at the ceiling, not above
// it; without the fence it would be 10 m up.
TEST(GeofenceTest, AVehicleCommandedOutHoldsAtTheFence) {
  Geofence f(box());
  std::array<double, 3> p = {0.0, 0.0, 0.5};
  double v = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const Command c = f.apply({0.0, 0.0, 1.0, 0.0}, p);
    v += (c.vz_mps - v) * 0.002 / 0.2;  // velocity tracking, 0.2 s time constant
    p[2] += v * 0.002;
  }
  EXPECT_LE(p[2], 1.5 + 0.05);
  EXPECT_GT(p[2], 1.45);
  EXPECT_EQ(f.breaches(), 0U);
}

// Tests disabled fences, lost positions and the parameter checks (each names its field).
TEST(GeofenceTest, DisabledLostPositionAndBadParameters) {
  GeofenceParams off = box();
  off.enabled = false;
  Geofence disabled(off);
  EXPECT_EQ(disabled.apply({0.0, 0.0, 1.0, 0.0}, {0.0, 0.0, 5.0}).vz_mps, 1.0);
  EXPECT_EQ(disabled.breaches(), 0U);
  Geofence f(box());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(f.apply({0.0, 0.0, 1.0, 0.0}, {nan, nan, nan}).vz_mps, 1.0);
  const auto error = [](GeofenceParams p) -> std::string {
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  GeofenceParams p = box();
  p.max_m[2] = -1.0;
  EXPECT_NE(error(p).find("geofence.max_m[z]"), std::string::npos) << error(p);
  p = box();
  p.min_m[0] = nan;
  EXPECT_NE(error(p).find("geofence.min_m[x]"), std::string::npos) << error(p);
  p = box();
  p.approach_time_s = 0.0;
  EXPECT_NE(error(p).find("geofence.approach_time_s"), std::string::npos) << error(p);
  p = box();
  p.breach_tolerance_m = -0.1;
  EXPECT_NE(error(p).find("geofence.breach_tolerance_m"), std::string::npos) << error(p);
  EXPECT_THROW(Geofence{p}, std::invalid_argument);
  EXPECT_EQ(error(box()), "");
}

}  // namespace
}  // namespace dvpf::vehicle_link
