// Tests of the command-shaping rule (core::shape_to_limits).
#include "dvpf/core/vehicle_limits.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace dvpf::core {
namespace {

VehicleLimits sim_limits() { return {2.0, 1.0, 2.0, 0.0}; }

// Tests that translation is scaled by the tighter of the horizontal and vertical limits (its
// direction kept) and the yaw rate clamped on its own.
TEST(VehicleLimitsTest, ScalesTranslationKeepingDirectionAndClampsYawOnItsOwn) {
  const VehicleLimits l = sim_limits();
  // Horizontal limit binds: |xy| 3 -> 2, so vz scales by 2/3 too.
  ShapedCommand s = shape_to_limits(Velocity4(3.0, 0.0, 0.6, 0.5), l);
  EXPECT_TRUE(s.translation_scaled);
  EXPECT_FALSE(s.yaw_clamped);
  EXPECT_NEAR(s.velocity[0], 2.0, 1e-12);
  EXPECT_NEAR(s.velocity[2], 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(s.velocity[3], 0.5);
  // Vertical limit binds: |vz| 2 -> 1, xy halves.
  s = shape_to_limits(Velocity4(1.0, -1.0, -2.0, -2.9), l);
  EXPECT_TRUE(s.translation_scaled);
  EXPECT_TRUE(s.yaw_clamped);
  EXPECT_NEAR(s.velocity[0], 0.5, 1e-12);
  EXPECT_NEAR(s.velocity[1], -0.5, 1e-12);
  EXPECT_NEAR(s.velocity[2], -1.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.velocity[3], -2.0);
  // Inside: unchanged, nothing flagged.
  const Velocity4 in(1.2, 1.2, 0.9, 1.99);
  s = shape_to_limits(in, l);
  EXPECT_FALSE(s.shaped());
  EXPECT_EQ(s.velocity, in);
  // At the limit up to rounding: not shaped.
  s = shape_to_limits(Velocity4(2.0 * (1.0 + 1e-12), 0.0, 0.0, 2.0), l);
  EXPECT_FALSE(s.shaped());
  // No limits: nothing happens.
  EXPECT_FALSE(shape_to_limits(Velocity4(50.0, 0.0, 9.0, 9.0), VehicleLimits{}).shaped());
}

// Tests invariants on random commands: the result is within every limit, the translation is
// parallel to the input's (same direction), and a command within the limits is unchanged.
TEST(VehicleLimitsTest, RandomCommandsEndWithinLimitsWithTheirDirection) {
  const VehicleLimits l = sim_limits();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  int shaped = 0;
  for (int i = 0; i < 2000; ++i) {
    const Velocity4 v(u(rng), u(rng), u(rng) * 0.5, u(rng));
    const ShapedCommand s = shape_to_limits(v, l);
    EXPECT_FALSE(exceeds_limits(s.velocity, l));
    EXPECT_EQ(s.shaped(), exceeds_limits(v, l));
    const Eigen::Vector3d a = v.head<3>(), b = s.velocity.head<3>();
    EXPECT_NEAR(a.dot(b), a.norm() * b.norm(), 1e-9 * a.squaredNorm());  // parallel, same way
    EXPECT_LE(b.norm(), a.norm() + 1e-12);
    shaped += s.shaped() ? 1 : 0;
  }
  EXPECT_GT(shaped, 500);  // the distribution does exercise the rule
}

// Tests the acceleration rule: the change of translation per step is at most a * dt, and the
// result stays within the speed limits.
TEST(VehicleLimitsTest, LimitsTheChangeOfTranslationToTheAccelerationLimit) {
  VehicleLimits l = sim_limits();
  l.max_accel_mps2 = 4.0;
  Velocity4 prev = Velocity4::Zero();
  int limited = 0;
  for (int k = 0; k < 50; ++k) {
    const Velocity4 target(3.0, 0.0, 0.0, 0.0);
    const ShapedCommand s = shape_to_limits(target, l, prev, 0.02);
    EXPECT_LE((s.velocity.head<3>() - prev.head<3>()).norm(), 4.0 * 0.02 * (1.0 + 1e-9));
    EXPECT_FALSE(exceeds_limits(s.velocity, l));
    limited += s.accel_limited ? 1 : 0;
    prev = s.velocity;
  }
  EXPECT_EQ(limited, 24);  // 0 -> 2 m/s at 0.08 m/s per step: the 25th step is exactly at it
  EXPECT_NEAR(prev[0], 2.0, 1e-9);
  // dt 0 (or no acceleration limit): rules 1 and 2 only.
  EXPECT_FALSE(shape_to_limits(Velocity4(1.0, 0, 0, 0), l, Velocity4::Zero(), 0.0).accel_limited);
}

// Tests that bad limits throw naming the field, and non-finite commands pass through.
TEST(VehicleLimitsTest, RejectsBadLimitsAndLeavesNonFiniteCommandsToTheCaller) {
  VehicleLimits l;
  l.max_yaw_rate_radps = -1.0;
  EXPECT_THROW(l.validate(), std::invalid_argument);
  try {
    l.validate();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_yaw_rate_radps"), std::string::npos);
  }
  l = sim_limits();
  l.max_accel_mps2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(l.validate(), std::invalid_argument);
  EXPECT_NO_THROW(sim_limits().validate());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const ShapedCommand s = shape_to_limits(Velocity4(nan, 9.0, 0.0, 0.0), sim_limits());
  EXPECT_FALSE(s.shaped());
  EXPECT_TRUE(std::isnan(s.velocity[0]));
}

}  // namespace
}  // namespace dvpf::core
