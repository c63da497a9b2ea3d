#include "dvpf/planner/circle_expert.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace dvpf::planner {
namespace {

// Tests that a kinematic vehicle (position += command * dt, no lag, so no lookahead) flown by
// the expert stays within 2 cm of the circle during the laps and that the flight ends done.
TEST(CircleExpertTest, KinematicVehicleFollowsTheCircle) {
  CircleExpertOptions o;
  o.radius_m = 1.0;
  o.speed_mps = 1.0;
  o.laps = 1;
  o.lookahead_s = 0.0;
  const CircleExpert e(o, 0.0);
  std::array<double, 4> s{0.0, 0.0, 1.0, 0.0};
  constexpr double kDt = 0.01;
  double worst_in_laps = 0.0;
  bool saw_laps = false;
  ExpertCommand c;
  for (double t = 0.0; t < e.duration_s() + 1.0; t += kDt) {
    c = e.command(t, s);
    for (int a = 0; a < 4; ++a)
      s[static_cast<std::size_t>(a)] += c.velocity[static_cast<std::size_t>(a)] * kDt;
    if (c.in_laps) {
      saw_laps = true;
      worst_in_laps = std::max(worst_in_laps, e.distance_to_circle_m({s[0], s[1], s[2]}));
    }
  }
  EXPECT_TRUE(saw_laps);
  EXPECT_LT(worst_in_laps, 0.02);
  EXPECT_TRUE(c.done);
}

// Tests that skip_takeoff starts at the centre and land_at_end=false ends hovering there.
TEST(CircleExpertTest, SkipTakeoffAndHoverAtEnd) {
  CircleExpertOptions o;
  o.land_at_end = false;
  const CircleExpert e(o, 0.0);
  const ExpertCommand first = e.command(0.0, {0.0, 0.0, 1.0, 0.0});
  EXPECT_NEAR(first.reference_m[2], o.center_m[2], 1e-6);
  const ExpertCommand last = e.command(e.duration_s() + 5.0, {0.0, 0.0, 1.0, 0.0});
  EXPECT_TRUE(last.done);
  EXPECT_NEAR(last.reference_m[2], o.center_m[2], 1e-3);
}

// Tests that invalid options are refused.
TEST(CircleExpertTest, RejectsBadOptions) {
  CircleExpertOptions o;
  o.radius_m = -1.0;
  EXPECT_THROW(CircleExpert(o, 0.0), std::invalid_argument);
  o = {};
  o.max_speed_mps = 0.0;
  EXPECT_THROW(CircleExpert(o, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace dvpf::planner
