#include "dvpf/core/step_selection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace dvpf::core {
namespace {

// Steps at 10 Hz: 20 steps of hover jitter (+-2 cm, alternating), then 20 steps moving at
// 0.3 m/s along x, z = 1 m throughout.
Demonstration hover_then_move() {
  Demonstration d;
  d.name = "hover_then_move";
  d.dt_s = 0.1;
  for (int t = 0; t < 20; ++t) d.state.emplace_back(t % 2 == 0 ? 0.02 : -0.02, 0.0, 1.0, 0.0);
  for (int t = 0; t <= 20; ++t) d.state.emplace_back(0.03 * t, 0.0, 1.0, 0.0);
  for (std::size_t t = 0; t + 1 < d.state.size(); ++t) d.action.push_back(d.executed_velocity(t));
  return d;
}

ActionBasis basis() { return ActionBasis(ActionScale{}); }

// Tests that the windowed speed drops hover jitter (0.4 m/s instantaneous, ~0 net) and keeps
// slow purposeful motion (0.3 m/s), where an instantaneous speed threshold cannot separate them.
TEST(StepSelectionTest, WindowedSpeedSeparatesHoverFromSlowMotion) {
  const Demonstration d = hover_then_move();
  d.validate();
  StepSelection sel;
  sel.min_window_speed_mps = 0.2;
  sel.speed_window_s = 1.0;  // +-5 steps
  const std::vector<bool> keep = select_steps(d, basis(), sel);
  ASSERT_EQ(keep.size(), d.steps());
  for (std::size_t t = 0; t < 14; ++t) EXPECT_FALSE(keep[t]) << "hover step " << t;
  for (std::size_t t = 25; t < d.steps(); ++t) EXPECT_TRUE(keep[t]) << "moving step " << t;
  // Without the window every step moves fast enough.
  const std::vector<bool> all = select_steps(d, basis(), StepSelection{});
  for (std::size_t t = 0; t < d.steps(); ++t) EXPECT_TRUE(all[t]) << t;
}

// Tests the altitude and cruise-band rules and the zero-action rule.
TEST(StepSelectionTest, AltitudeCruiseBandAndZeroActions) {
  Demonstration d = hover_then_move();
  for (std::size_t t = 0; t < 5; ++t) d.state[t].z() = 0.2;
  for (std::size_t t = 5; t < 10; ++t) d.state[t].z() = 0.85;
  d.action[30] = Velocity4::Zero();
  StepSelection sel;
  sel.min_altitude_m = 0.5;
  std::vector<bool> keep = select_steps(d, basis(), sel);
  for (std::size_t t = 0; t < d.steps(); ++t) EXPECT_EQ(keep[t], t >= 5 && t != 30) << t;
  sel.cruise_band_m = 0.1;  // top 1.0 m: z >= 0.9
  keep = select_steps(d, basis(), sel);
  for (std::size_t t = 0; t < d.steps(); ++t) EXPECT_EQ(keep[t], t >= 10 && t != 30) << t;
}

// Tests that bad selections are refused with the field named.
// Tests that skip_landing drops the final hover, the vertical descent and the rest on the
// floor, and keeps the take-off and the horizontal flight before them, also a vertical climb
// in the middle of the flight (only the run at the end is the landing).
TEST(StepSelectionTest, SkipLandingDropsTheFinalDescentOnly) {
  Demonstration d;
  d.name = "takeoff_fly_land";
  d.dt_s = 0.1;
  for (int t = 0; t < 10; ++t) d.state.emplace_back(0.0, 0.0, 0.1 * t, 0.0);             // climb
  for (int t = 0; t < 20; ++t) d.state.emplace_back(0.05 * t, 0.0, 1.0, 0.0);            // fly
  for (int t = 0; t < 10; ++t) d.state.emplace_back(1.0, 0.0, 1.0 + 0.05 * t, 0.0);      // climb
  for (int t = 0; t < 20; ++t) d.state.emplace_back(1.0 + 0.05 * t, 0.0, 1.5, 0.0);      // fly
  for (int t = 0; t < 10; ++t) d.state.emplace_back(2.0, t % 2 ? 0.01 : 0.0, 1.5, 0.0);  // hover
  for (int t = 0; t <= 15; ++t) d.state.emplace_back(2.0, 0.0, 1.5 - 0.1 * t, 0.0);      // descend
  for (std::size_t t = 0; t + 1 < d.state.size(); ++t) d.action.push_back(d.executed_velocity(t));
  d.validate();
  StepSelection sel;
  sel.speed_window_s = 0.2;  // +-1 step
  sel.skip_landing = true;
  const std::vector<bool> keep = select_steps(d, basis(), sel);
  const std::vector<bool> all = select_steps(d, basis(), StepSelection{});
  for (std::size_t t = 0; t < 9; ++t) EXPECT_TRUE(keep[t]) << "take-off step " << t;
  for (std::size_t t = 31; t < 39; ++t) EXPECT_TRUE(keep[t]) << "mid-flight climb step " << t;
  for (std::size_t t = 41; t < 58; ++t) EXPECT_TRUE(keep[t]) << "flight step " << t;
  for (std::size_t t = 61; t < d.steps(); ++t) {
    EXPECT_FALSE(keep[t]) << "landing step " << t;
    if (t > 70) {
      EXPECT_TRUE(all[t]) << "descent step " << t << " (selected without skip_landing)";
    }
  }
  sel.landing_max_xy_speed_mps = -1.0;
  EXPECT_THROW(sel.validate(), std::invalid_argument);
}

TEST(StepSelectionTest, RejectsBadValues) {
  const auto message = [](const StepSelection& s) {
    try {
      s.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  StepSelection s;
  s.min_window_speed_mps = -1.0;
  EXPECT_NE(message(s).find("min_window_speed_mps"), std::string::npos);
  s = {};
  s.speed_window_s = std::nan("");
  EXPECT_NE(message(s).find("speed_window_s"), std::string::npos);
  s = {};
  s.min_altitude_m = std::nan("");
  EXPECT_NE(message(s).find("min_altitude_m"), std::string::npos);
  s = {};
  s.cruise_band_m = -0.1;
  EXPECT_NE(message(s).find("cruise_band_m"), std::string::npos);
  s = {};
  s.min_scaled_l1 = -1.0;
  EXPECT_NE(message(s).find("min_scaled_l1"), std::string::npos);
}

}  // namespace
}  // namespace dvpf::core
