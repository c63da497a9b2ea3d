// Tests of the simulated motion-capture sensor.
#include "dvpf/sim/mocap.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"

namespace dvpf::sim {
namespace {

// Tests sub-millimetre noise, the 100 Hz slot times and the dropout rate.
TEST(MocapTest, NoiseIsSubMillimetreAndDropoutsAreRare) {
  MocapParams p;
  p.dropout_probability = 0.01;
  MocapSensor sensor(p, 9);
  RigidBodyState truth;
  truth.p_W_m = Eigen::Vector3d(1.0, 2.0, 0.5);
  const int n = 20000;
  int delivered = 0;
  double sum_sq = 0.0;
  std::uint64_t prev_seq = 0;
  int gaps = 0;
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(sensor.next_sample_ns(), k * 10'000'000LL);
    if (auto s = sensor.sample(truth)) {
      if (delivered > 0 && s->sequence != prev_seq + 1) ++gaps;
      prev_seq = s->sequence;
      ++delivered;
      sum_sq += (s->p_W_m - truth.p_W_m).squaredNorm();
    }
  }
  const double std_per_axis = std::sqrt(sum_sq / (3.0 * delivered));
  EXPECT_LT(std_per_axis, 0.001);
  EXPECT_NEAR(std_per_axis, p.position_noise_std_m, 0.00003);
  const double dropped = 1.0 - static_cast<double>(delivered) / n;
  EXPECT_GT(dropped, 0.01);  // each dropout lasts several samples
  EXPECT_LT(dropped, 0.06);
  EXPECT_GT(gaps, 50);
}

// Tests that the same seed gives the same samples.
TEST(MocapTest, IsDeterministicBySeed) {
  MocapSensor a(MocapParams{}, 1), b(MocapParams{}, 1), c(MocapParams{}, 2);
  RigidBodyState truth;
  auto sa = a.sample(truth), sb = b.sample(truth), sc = c.sample(truth);
  ASSERT_TRUE(sa && sb && sc);
  EXPECT_EQ(sa->p_W_m, sb->p_W_m);
  EXPECT_NE(sa->p_W_m, sc->p_W_m);
}

// Tests that invalid parameters are rejected.
TEST(MocapTest, RejectsInvalidParams) {
  MocapParams p;
  p.rate_hz = 0.0;
  EXPECT_THROW(MocapSensor(p, 0), SimError);
  p = MocapParams{};
  p.dropout_probability = 1.0;
  EXPECT_THROW(MocapSensor(p, 0), SimError);
  p = MocapParams{};
  p.position_noise_std_m = -1.0;
  EXPECT_THROW(MocapSensor(p, 0), SimError);
}

}  // namespace
}  // namespace dvpf::sim
