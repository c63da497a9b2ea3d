#include "dvpf/core/belief_tracker.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace dvpf::core {
namespace {

DynamicsModel test_model() {
  DynamicsModel m;
  m.lattice = testing::test_spec(20, 20, 10, 8);
  m.dt_s = 0.1;
  m.scale = ActionScale::from_lattice(Lattice(m.lattice), m.dt_s);
  m.transition = testing::axis_kernels(0.8, 0.05);
  return m;
}

constexpr std::int64_t kMs = 1'000'000;

// Tests that a pose stream at 100 Hz with a model step of 0.1 s runs one filter step per 0.1 s
// and that the belief mean follows a vehicle moving along +x.
TEST(BeliefTracker, TracksAMovingVehicleAtTheModelRate) {
  BeliefTracker tracker(test_model(), {});
  const Velocity4 v(0.5, 0.0, 0.0, 0.0);
  for (int k = 0; k <= 200; ++k) {
    const std::int64_t t = k * 10 * kMs;
    tracker.on_command(t, v);
    tracker.on_pose(t, State4(0.3 + 0.5 * 0.01 * k, 0.9, 0.4, 0.2));
  }
  EXPECT_EQ(tracker.counters().poses, 201u);
  EXPECT_EQ(tracker.counters().filter_steps, 21u);
  EXPECT_EQ(tracker.counters().reinitialisations, 0u);
  EXPECT_NEAR(tracker.belief().mass(), 1.0, 1e-9);
  EXPECT_NEAR(tracker.mean()[0], 1.3, 0.05);
  EXPECT_NEAR(tracker.mean()[1], 0.9, 0.05);
}

// Tests that bad input is rejected and counted and leaves the belief intact.
TEST(BeliefTracker, RejectsAndCountsBadInput) {
  BeliefTracker tracker(test_model(), {});
  EXPECT_TRUE(tracker.on_pose(0, State4(0.5, 0.5, 0.4, 0.0)));
  EXPECT_FALSE(tracker.on_pose(kMs, State4(std::nan(""), 0.5, 0.4, 0.0)));
  EXPECT_FALSE(tracker.on_command(kMs, Velocity4(INFINITY, 0, 0, 0)));
  EXPECT_TRUE(tracker.on_pose(200 * kMs, State4(0.5, 0.5, 0.4, 0.0)));
  EXPECT_FALSE(tracker.on_pose(100 * kMs, State4(0.5, 0.5, 0.4, 0.0)));  // time went back
  EXPECT_EQ(tracker.counters().rejected_poses, 2u);
  EXPECT_EQ(tracker.counters().rejected_commands, 1u);
  EXPECT_NEAR(tracker.belief().mass(), 1.0, 1e-9);
  EXPECT_TRUE(tracker.on_pose(300 * kMs, State4(9.0, 0.5, 0.4, 0.0)));  // outside: clamped
  EXPECT_EQ(tracker.counters().clamped_poses, 1u);
}

// Tests that one pose stamped far in the future cannot lock the tracker out: the stream behind
// it is rejected for timeline_reset_after poses, then taken as the timeline (counted), and
// filter steps resume; scattered late poses (not an ordered stream) never reset it.
TEST(BeliefTracker, AFutureStampDoesNotLockTheTrackerOut) {
  BeliefTracker::Options o;
  o.timeline_reset_after = 10;
  BeliefTracker tracker(test_model(), o);
  for (int k = 0; k <= 20; ++k) tracker.on_pose(k * 10 * kMs, State4(0.5, 0.5, 0.4, 0.0));
  const auto steps = tracker.counters().filter_steps;
  EXPECT_TRUE(tracker.on_pose(std::numeric_limits<std::int64_t>::max() - 1,
                              State4(0.5, 0.5, 0.4, 0.0)));  // a gap: restarts from it
  std::int64_t t = 210 * kMs;
  for (int k = 0; k < 9; ++k, t += 10 * kMs) {
    EXPECT_FALSE(tracker.on_pose(t, State4(0.5, 0.5, 0.4, 0.0))) << k;
  }
  EXPECT_EQ(tracker.counters().timeline_resets, 0u);
  EXPECT_TRUE(tracker.on_pose(t, State4(0.6, 0.5, 0.4, 0.0)));  // the 10th: the timeline
  EXPECT_EQ(tracker.counters().timeline_resets, 1u);
  t += 10 * kMs;
  for (int k = 0; k < 30; ++k, t += 10 * kMs) tracker.on_pose(t, State4(0.6, 0.5, 0.4, 0.0));
  EXPECT_GE(tracker.counters().filter_steps, steps + 1 + 3);
  EXPECT_NEAR(tracker.mean()[0], 0.6, 0.05);
  // Late poses that go back and forth are not a timeline: no reset.
  const std::int64_t newest = t;
  for (int k = 0; k < 40; ++k) {
    EXPECT_FALSE(
        tracker.on_pose(newest - (k % 2 == 0 ? 500 : 100) * kMs, State4(0.6, 0.5, 0.4, 0.0)));
  }
  EXPECT_EQ(tracker.counters().timeline_resets, 1u);
}

// Tests that a new model on another lattice restarts the belief from the next pose.
TEST(BeliefTracker, NewLatticeRestartsTheBelief) {
  BeliefTracker tracker(test_model(), {});
  tracker.on_pose(0, State4(0.5, 0.5, 0.4, 0.0));
  ASSERT_TRUE(tracker.initialised());
  DynamicsModel m = test_model();
  m.lattice.x.bins = 15;
  tracker.set_model(m);
  EXPECT_FALSE(tracker.initialised());
  EXPECT_TRUE(tracker.on_pose(10 * kMs, State4(0.5, 0.5, 0.4, 0.0)));
  EXPECT_EQ(tracker.lattice().nx(), 15);
}

}  // namespace
}  // namespace dvpf::core
