#include "dvpf/planner/planner.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "dvpf/msg_codec/conversions.hpp"
#include "test_fields.hpp"

namespace dvpf::planner {
namespace {

using testing::prefer_action;
using testing::small_spec;

constexpr double kTol = 1e-9;

msg::SparseBelief belief_at(const core::LatticeSpec& spec, const core::State4& s) {
  const core::Lattice l(spec);
  const core::SparseBelief b = core::SparseBelief::from_memberships(l.memberships(s));
  return msg_codec::to_msg(b, l, s, {});
}

// Tests that dvpf mode waits (counted) until a field is installed.
TEST(PlannerTest, DvpfWaitsForAField) {
  Planner p(PlannerOptions{});
  EXPECT_FALSE(p.decide_state(0, {0.0, 0.0, 1.0, 0.0}).has_value());
  EXPECT_FALSE(p.decide_belief(0, belief_at(small_spec(), {0.0, 0.0, 1.0, 0.0})).has_value());
  EXPECT_EQ(p.counters().waiting_for_field, 2U);
}

// Tests that a field preferring +x gives a command mostly along +x, over the belief (QMDP).
TEST(PlannerTest, DvpfFollowsTheFieldOverTheBelief) {
  PlannerOptions o;
  o.temperature = 0.05;  // nearly one-hot
  o.fallback_scaled_speed = 1.0;
  Planner p(o);
  p.set_policy_field(prefer_action(small_spec(), static_cast<int>(core::Action::kPosX)));
  const auto v = p.decide_belief(0, belief_at(small_spec(), {0.3, -0.2, 1.0, 0.4}));
  ASSERT_TRUE(v.has_value());
  const double cell_speed = 0.5 / o.dt_s;  // one 0.5 m cell per step
  EXPECT_NEAR((*v)[0], cell_speed, 1e-3 * cell_speed);
  EXPECT_NEAR((*v)[1], 0.0, 1e-3 * cell_speed);
  EXPECT_EQ(p.counters().decisions, 1U);
}

// Tests that commands are shaped to the vehicle limits (translation scaled with its direction
// kept, yaw rate clamped on its own) and counted, in every mode's output path.
TEST(PlannerTest, ShapesCommandsToTheVehicleLimitsAndCountsIt) {
  PlannerOptions o;
  o.temperature = 0.05;
  o.fallback_scaled_speed = 1.0;
  o.limits = {2.0, 1.0, 2.0, 0.0};
  Planner p(o);
  p.set_policy_field(prefer_action(small_spec(), static_cast<int>(core::Action::kPosX)));
  auto v = p.decide_belief(0, belief_at(small_spec(), {0.3, -0.2, 1.0, 0.4}));
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(std::hypot((*v)[0], (*v)[1]), 2.0, 1e-9);  // 8 m/s asked, 2 m/s limit
  EXPECT_GT((*v)[0], 1.99);
  EXPECT_EQ(p.counters().commands_shaped, 1U);
  EXPECT_EQ(p.counters().translation_scaled, 1U);
  p.set_policy_field(prefer_action(small_spec(), static_cast<int>(core::Action::kNegYaw)));
  v = p.decide_state(1'000'000, {0.3, -0.2, 1.0, 0.4});
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR((*v)[3], -2.0, 1e-9);
  EXPECT_EQ(p.counters().yaw_clamped, 1U);
  // Without limits the same field asks for more than 2 rad/s.
  p.set_vehicle_limits({});
  v = p.decide_state(2'000'000, {0.3, -0.2, 1.0, 0.4});
  ASSERT_TRUE(v.has_value());
  EXPECT_LT((*v)[3], -2.5);
  EXPECT_EQ(p.counters().commands_shaped, 2U);
  EXPECT_THROW(p.set_vehicle_limits({-1.0, 0.0, 0.0, 0.0}), std::invalid_argument);
}

// Tests that a field's own run-time parameters override the planner's: the field's action
// scale sets the commanded speed and its temperature the mix, whatever the planner's dt_s and
// temperature say; without them the planner's apply.
TEST(PlannerTest, FieldParametersOverrideThePlannersOwn) {
  PlannerOptions o;
  o.temperature = 100.0;  // y nearly uniform: d = sum_j y_j e_j keeps Q's 2:1 ratio of x to y
  o.dt_s = 1.0;           // one scaled unit = one 0.5 m cell per second
  o.fallback_scaled_speed = 1.0;
  Planner p(o);
  msg_codec::DecodedPolicyField f =
      prefer_action(small_spec(), static_cast<int>(core::Action::kPosX));
  const std::size_t cells = core::Lattice(small_spec()).size();
  for (std::size_t s = 0; s < cells; ++s)
    f.q[static_cast<std::size_t>(core::Action::kPosY) * cells + s] = 0.5F;
  const core::State4 at{0.3, -0.2, 1.0, 0.4};
  // The planner's parameters: x : y = 2 : 1 of one unit at 0.5 m/s.
  p.set_policy_field(f);
  const auto w = p.decide_belief(0, belief_at(small_spec(), at));
  ASSERT_TRUE(w.has_value());
  EXPECT_NEAR((*w)[0], 0.5 * 2.0 / 3.0, 2e-3);
  EXPECT_NEAR((*w)[1], 0.5 * 1.0 / 3.0, 2e-3);
  // The field's: temperature 0.05 (nearly one-hot +x), one unit = 2 m/s along x.
  f.parameters.temperature = 0.05;
  f.parameters.scale = {2.0, 2.0, 1.0, 3.0};
  p.set_policy_field(f);
  const auto v = p.decide_belief(0, belief_at(small_spec(), at));
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR((*v)[0], 2.0, 2e-3);
  EXPECT_NEAR((*v)[1], 0.0, 2e-3);
}

// Tests that vanilla mode gives the unit basis velocity at the nominal speed.
TEST(PlannerTest, VanillaGivesUnitBasisVelocity) {
  PlannerOptions o;
  o.mode = PlannerMode::kVanilla;
  Planner p(o);
  p.set_policy_field(prefer_action(small_spec(), static_cast<int>(core::Action::kNegZ)));
  const auto v = p.decide_belief(0, belief_at(small_spec(), {0.0, 0.0, 1.2, 0.0}));
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR((*v)[0], 0.0, kTol);
  EXPECT_NEAR((*v)[2], -0.5 / o.dt_s, kTol);
  EXPECT_NEAR((*v)[3], 0.0, kTol);
}

// Tests that a belief on another lattice falls back to its mean state (counted).
TEST(PlannerTest, BeliefOnAnotherLatticeFallsBackToItsMean) {
  Planner p(PlannerOptions{});
  p.set_policy_field(prefer_action(small_spec(), 0));
  core::LatticeSpec other = small_spec();
  other.x.bins = 5;
  EXPECT_TRUE(p.decide_belief(0, belief_at(other, {0.0, 0.0, 1.0, 0.0})).has_value());
  EXPECT_EQ(p.counters().belief_fallbacks, 1U);
}

// Tests that non-finite inputs give no command (counted) and bad fields are refused.
TEST(PlannerTest, RejectsBadInputsAndFields) {
  Planner p(PlannerOptions{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.set_policy_field(prefer_action(small_spec(), 0));
  EXPECT_FALSE(p.decide_state(0, {nan, 0.0, 1.0, 0.0}).has_value());
  msg::SparseBelief b = belief_at(small_spec(), {0.0, 0.0, 1.0, 0.0});
  b.mean_x_m = nan;
  EXPECT_FALSE(p.decide_belief(0, b).has_value());
  EXPECT_EQ(p.counters().bad_inputs, 2U);
  msg_codec::DecodedPolicyField bad = prefer_action(small_spec(), 0);
  bad.q.pop_back();
  EXPECT_THROW(p.set_policy_field(bad), std::invalid_argument);
  EXPECT_EQ(p.counters().fields_rejected, 1U);
  EXPECT_TRUE(p.has_policy_field());  // the previous field is kept
}

// Tests that the input gate follows one stream: a sample of another lattice or stamped far from
// the stream is refused (counted) and does not move the stream; the stream goes on after it.
TEST(InputGateTest, RefusesMisfitsBetweenTheStreamsSamples) {
  InputGate g;  // 5 s, confirm after 8
  msg::LatticeSpec a;
  msg::LatticeSpec other = a;
  other.x_bins = 33;
  constexpr std::int64_t kS = 1'000'000'000;
  EXPECT_TRUE(g.admit(100 * kS, a));
  EXPECT_TRUE(g.admit(100 * kS + kS / 16, a));
  EXPECT_FALSE(g.admit(100 * kS + kS / 8, other));                         // other lattice
  EXPECT_FALSE(g.admit(std::numeric_limits<std::int64_t>::max() - 1, a));  // far future
  EXPECT_FALSE(g.admit(std::numeric_limits<std::int64_t>::min() + 1, a));  // far past
  EXPECT_FALSE(g.admit(100 * kS + 6 * kS, a));                             // a 6 s jump
  EXPECT_FALSE(g.admit(100 * kS, std::nullopt));                           // a pose
  EXPECT_TRUE(g.admit(100 * kS + kS / 4, a));                              // the stream goes on
  EXPECT_TRUE(g.admit(100 * kS - 4 * kS, a));  // late but within the jump: admitted
  EXPECT_EQ(g.counters().refused, 5U);
  EXPECT_EQ(g.counters().switches, 0U);
  // Seven misfits in a row that agree, each broken by one sample of the stream: never taken.
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < 7; ++i) EXPECT_FALSE(g.admit(900 * kS + i * kS / 16, other));
    EXPECT_TRUE(g.admit(100 * kS + kS / 2, a));
  }
  EXPECT_EQ(g.counters().switches, 0U);
}

// Tests that confirm_after consecutive, mutually consistent misfits become the stream (a tracker
// restarted on another lattice, a clock reset), and that the old stream is then refused.
TEST(InputGateTest, AConfirmedRunBecomesTheStream) {
  InputGateOptions o;
  o.confirm_after = 4;
  InputGate g(o);
  msg::LatticeSpec a;
  msg::LatticeSpec other = a;
  other.z_bins = 7;
  constexpr std::int64_t kS = 1'000'000'000;
  EXPECT_TRUE(g.admit(50 * kS, a));
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(g.admit(10 * kS + i * kS / 16, other)) << i;
  EXPECT_TRUE(g.admit(10 * kS + 3 * kS / 16, other));  // the fourth in a row
  EXPECT_EQ(g.counters().switches, 1U);
  EXPECT_TRUE(g.admit(10 * kS + 4 * kS / 16, other));
  EXPECT_FALSE(g.admit(50 * kS, a));  // the old stream is now the misfit
  // Misfits out of order do not confirm each other.
  for (int i = 0; i < 6; ++i) EXPECT_FALSE(g.admit((i % 2 ? 30 : 29) * kS, other)) << i;
  EXPECT_EQ(g.counters().switches, 1U);
}

// Tests that the gate's options are checked with the field named.
TEST(InputGateTest, RejectsBadOptions) {
  for (const double jump : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), 1e9}) {
    InputGateOptions o;
    o.max_stamp_jump_s = jump;
    EXPECT_THROW(InputGate{o}, std::invalid_argument) << jump;
  }
  InputGateOptions o;
  o.confirm_after = 0;
  try {
    InputGate g{o};
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("confirm_after"), std::string::npos) << e.what();
  }
}

// Tests that the planner acts on no belief of another stream: in expert mode a well-formed
// belief of another lattice, or one stamped near INT64_MAX (which would end the expert's flight),
// gives no command (counted), and the expert's time law goes on from the real stream.
TEST(PlannerTest, ExpertActsOnlyOnTheStreamItFollows) {
  PlannerOptions o;
  o.mode = PlannerMode::kExpert;
  Planner p(o);
  constexpr std::int64_t kS = 1'000'000'000;
  const msg::SparseBelief real = belief_at(small_spec(), {0.0, 0.0, 1.0, 0.0});
  msg::SparseBelief at = real;
  at.header.stamp_ns = 10 * kS;
  ASSERT_TRUE(p.decide_belief(at.header.stamp_ns, at).has_value());
  core::LatticeSpec other_spec = small_spec();
  other_spec.x.bins = 5;
  const msg::SparseBelief other = belief_at(other_spec, {0.0, 0.0, 1.0, 0.0});
  EXPECT_FALSE(p.decide_belief(10 * kS + kS / 16, other).has_value());
  EXPECT_FALSE(p.decide_belief(std::numeric_limits<std::int64_t>::max() - 1, real).has_value());
  EXPECT_EQ(p.counters().inputs_gated, 2U);
  ASSERT_TRUE(p.decide_belief(11 * kS, real).has_value());
  ASSERT_TRUE(p.last_expert_command().has_value());
  EXPECT_FALSE(p.last_expert_command()->done);
  EXPECT_EQ(p.expert_start_ns(), 10 * kS);
  EXPECT_EQ(p.counters().decisions, 2U);
}

// Tests that poses pass a gate of their own: a pose stamped far from the pose stream is refused.
TEST(PlannerTest, ExpertOnPosesRefusesAFarStamp) {
  PlannerOptions o;
  o.mode = PlannerMode::kExpert;
  Planner p(o);
  constexpr std::int64_t kS = 1'000'000'000;
  ASSERT_TRUE(p.decide_state(10 * kS, {0.0, 0.0, 1.0, 0.0}).has_value());
  EXPECT_FALSE(p.decide_state(std::numeric_limits<std::int64_t>::max() - 1, {0.0, 0.0, 1.0, 0.0})
                   .has_value());
  EXPECT_EQ(p.counters().inputs_gated, 1U);
  ASSERT_TRUE(p.decide_state(10 * kS + kS / 100, {0.0, 0.0, 1.0, 0.0}).has_value());
  EXPECT_FALSE(p.last_expert_command()->done);
}

// Tests that a field above kMaxFieldCells is refused (counted, the previous field kept) before
// anything is allocated for its lattice.
TEST(PlannerTest, RefusesAFieldAboveTheSizeLimit) {
  Planner p(PlannerOptions{});
  p.set_policy_field(prefer_action(small_spec(), 0));
  msg_codec::DecodedPolicyField huge = prefer_action(small_spec(), 0);
  huge.lattice.x.bins = 2048;
  huge.lattice.y.bins = 2048;  // 2048 x 2048 x z x yaw cells; the values are not even there
  try {
    p.set_policy_field(huge);
    FAIL() << "a field above the limit was installed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("above the limit of 4194304 cells"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(p.counters().fields_rejected, 1U);
  EXPECT_TRUE(p.has_policy_field());
}

// Tests that expert mode starts at its first input and commands towards the circle start.
TEST(PlannerTest, ExpertStartsAtTheFirstInput) {
  PlannerOptions o;
  o.mode = PlannerMode::kExpert;
  Planner p(o);
  const auto v = p.decide_state(5'000'000'000, {0.0, 0.0, 1.0, 0.0});
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(p.expert_start_ns(), 5'000'000'000);
  // The start reference is the centre (-0.1, -0.1, 0.77): the command points there.
  EXPECT_LT((*v)[0], 0.0);
  EXPECT_LT((*v)[2], 0.0);
  EXPECT_THROW(parse_mode("fly"), std::invalid_argument);
  EXPECT_EQ(parse_mode("vanilla"), PlannerMode::kVanilla);
}

// Tests that bad options are refused with the field named.
TEST(PlannerTest, RejectsBadOptions) {
  PlannerOptions o;
  o.temperature = 0.0;
  try {
    Planner p(o);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("temperature"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dvpf::planner
