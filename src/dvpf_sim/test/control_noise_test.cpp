// Tests of the Ornstein-Uhlenbeck control noise.
#include "dvpf/sim/control_noise.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"

namespace dvpf::sim {
namespace {

// Tests the stationary standard deviation, zero when disabled, and seeding.
TEST(ControlNoiseTest, HasConfiguredStdAndIsSeeded) {
  ControlNoiseParams p;
  p.std_mps = 0.2;
  ControlNoise a(p, 3), b(p, 3);
  double sum_sq = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d v = a.advance(0.001);
    EXPECT_EQ(v, b.advance(0.001));
    sum_sq += v.x() * v.x();
  }
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.2, 0.03);
  ControlNoise off(ControlNoiseParams{}, 3);
  EXPECT_EQ(off.advance(0.001), Eigen::Vector3d::Zero());
  p.time_constant_s = 0.0;
  EXPECT_THROW(ControlNoise(p, 0), SimError);
}

}  // namespace
}  // namespace dvpf::sim
