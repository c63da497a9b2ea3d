#include "dvpf/core/path_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "dvpf/core/rollout.hpp"

namespace dvpf::core {
namespace {

constexpr double kDt = 0.0625;
constexpr double kRadius = 1.5;
constexpr double kCruiseZ = 0.8;
constexpr double kFloorZ = 0.05;
constexpr double kSpeed = 1.2;  // m/s on the circle
constexpr double kClimb = 0.5;  // m/s up and down

// A demonstration like the real flights: rest on the floor, climb at (r, 0), hover 3 s, fly
// `laps` circles in `direction` (-1 clockwise as the real flights, +1 counter-clockwise),
// optionally descend and rest again. `stop_after_m` > 0: the circle stops after that arc
// length and the vehicle hovers there to the end (a stalled rollout).
struct CircleFlight {
  double laps = 2.0;
  double direction = -1.0;
  bool land = true;
  double stop_after_m = 0.0;
  double offset_m = 0.0;  ///< added to x (a rollout a little off the path)
};

std::vector<State4> fly(const CircleFlight& c) {
  std::vector<State4> s;
  const auto at = [&](double theta, double z) {
    return State4(kRadius * std::cos(theta) + c.offset_m, kRadius * std::sin(theta), z,
                  theta + c.direction * std::numbers::pi / 2);
  };
  for (int i = 0; i < 16; ++i) s.push_back(at(0.0, kFloorZ));
  for (double z = kFloorZ; z < kCruiseZ; z += kClimb * kDt) s.push_back(at(0.0, z));
  for (int i = 0; i < 48; ++i) s.push_back(at(0.0, kCruiseZ));
  const double arc = c.laps * 2.0 * std::numbers::pi * kRadius;
  const double fly_m = c.stop_after_m > 0.0 ? c.stop_after_m : arc;
  double theta = 0.0;
  for (double d = 0.0; d < arc; d += kSpeed * kDt) {
    if (d < fly_m) theta = c.direction * d / kRadius;
    s.push_back(at(theta, kCruiseZ));
  }
  if (c.land) {
    for (double z = kCruiseZ; z > kFloorZ; z -= kClimb * kDt) s.push_back(at(theta, z));
    for (int i = 0; i < 16; ++i) s.push_back(at(theta, kFloorZ));
  }
  return s;
}

Demonstration demonstration() {
  Demonstration d;
  d.name = "circle";
  d.dt_s = kDt;
  d.state = fly({});
  for (std::size_t t = 0; t + 1 < d.state.size(); ++t) d.action.push_back(d.executed_velocity(t));
  return d;
}

class PathMetricsTest : public ::testing::Test {
 protected:
  Lattice lattice_{LatticeSpec{}};  // 5 x 5 x 2 m: diagonal 7.35 m
  Demonstration demo_ = demonstration();
  // The targets: progress >= 0.9 with symmetric deviation <= 0.03.
  static bool passes(const RolloutScore& s) { return s.progress >= 0.9 && s.symmetric <= 0.03; }
};

// Tests that a rollout flying the demonstrated path (5 cm off, same take-off and landing)
// passes every metric.
TEST_F(PathMetricsTest, AGoodRolloutPasses) {
  const std::vector<State4> good = fly({.offset_m = 0.05});
  const RolloutScore s = score_rollout(lattice_, good, demo_);
  EXPECT_GT(s.progress, 0.97);
  EXPECT_LT(s.symmetric, 0.01);
  EXPECT_TRUE(passes(s));
  // Rest before take-off, hover and rest after landing: 80 of ~420 2-s windows, plus the
  // windows that straddle their edges (climb and descent at 0.5 m/s).
  EXPECT_LT(s.stuck_fraction, 0.35);
  EXPECT_TRUE(s.takeoff_applicable && s.takeoff);
  EXPECT_TRUE(s.landing_applicable && s.landing);
  // The demonstration against itself.
  const RolloutScore self = score_rollout(lattice_, demo_.state, demo_);
  EXPECT_NEAR(self.progress, 1.0, 1e-9);
  EXPECT_NEAR(self.symmetric, 0.0, 1e-12);
}

// Tests that a rollout that takes off, flies a quarter lap and stays there fails on progress
// and is mostly stuck, although its paper deviation (rollout -> path) is perfect.
TEST_F(PathMetricsTest, AStalledRolloutFails) {
  const double quarter = 0.5 * std::numbers::pi * kRadius;
  const std::vector<State4> stalled = fly({.land = false, .stop_after_m = quarter});
  const RolloutScore s = score_rollout(lattice_, stalled, demo_);
  EXPECT_LT(s.to_path, 1e-3);  // the paper's deviation cannot tell
  EXPECT_LT(s.progress, 0.25);
  EXPECT_GT(s.stuck_fraction, 0.7);
  EXPECT_FALSE(passes(s));
  EXPECT_TRUE(s.takeoff);
  EXPECT_FALSE(s.landing);
  // Never leaving the start: no progress, stuck throughout, no take-off.
  const std::vector<State4> rest(demo_.state.size(), demo_.state.front());
  const RolloutScore r = score_rollout(lattice_, rest, demo_);
  EXPECT_NEAR(r.progress, 0.0, 1e-12);
  EXPECT_NEAR(r.stuck_fraction, 1.0, 1e-12);
  EXPECT_FALSE(r.takeoff);
  EXPECT_FALSE(passes(r));
}

// Tests that a rollout flying the same circle backwards (counter-clockwise) fails on progress
// although it covers the path (its symmetric deviation is as good as a forward flight's).
TEST_F(PathMetricsTest, ABackwardsCircleFails) {
  const std::vector<State4> backwards = fly({.direction = +1.0});
  const RolloutScore s = score_rollout(lattice_, backwards, demo_);
  EXPECT_LT(s.symmetric, 0.01);
  EXPECT_LT(s.progress, 0.1);  // the climb only
  EXPECT_FALSE(passes(s));
  EXPECT_LT(s.stuck_fraction, 0.35);
}

// Tests that a rollout that circles instead of landing keeps its progress (the landing is a
// small part of the arc) but does not reproduce the landing.
TEST_F(PathMetricsTest, CirclingOnDoesNotLand) {
  CircleFlight c;
  c.laps = 2.3;
  c.land = false;
  const RolloutScore s = score_rollout(lattice_, fly(c), demo_);
  EXPECT_GT(s.progress, 0.9);
  EXPECT_TRUE(s.takeoff);
  EXPECT_FALSE(s.landing);
}

// Tests the building blocks: arc length ignores hover jitter, stuck windows, phase detection.
TEST_F(PathMetricsTest, BuildingBlocks) {
  std::vector<State4> jitter;
  for (int i = 0; i < 200; ++i) jitter.emplace_back(0.02 * ((i % 3) - 1), 0.0, 1.0, 0.0);
  jitter.emplace_back(1.0, 0.0, 1.0, 0.0);
  EXPECT_NEAR(path_arc_length(jitter), 1.02, 1e-9);  // from (-0.02, 0, 1) to (1, 0, 1)
  std::vector<State4> line;
  for (int i = 0; i < 100; ++i) line.emplace_back(0.1 * i, 0.0, 1.0, 0.0);
  EXPECT_NEAR(stuck_fraction(line, 0.1), 0.0, 1e-12);  // 2 m per 2 s
  EXPECT_NEAR(stuck_fraction(line, 0.5), 0.0, 1e-12);  // 0.4 m per 2 s
  EXPECT_NEAR(stuck_fraction(line, 1.0), 1.0, 1e-12);  // 0.2 m per 2 s
  std::vector<State4> slow;
  for (int i = 0; i < 100; ++i) slow.emplace_back(0.01 * i, 0.0, 1.0, 0.0);
  EXPECT_NEAR(stuck_fraction(slow, 0.1), 1.0, 1e-12);  // 0.2 m per 2 s
  EXPECT_NEAR(stuck_fraction(std::vector<State4>(3, State4::Zero()), 1.0), 1.0, 1e-12);
  EXPECT_TRUE(has_takeoff(demo_.state));
  EXPECT_TRUE(has_landing(demo_.state));
  EXPECT_FALSE(has_takeoff(line));
  EXPECT_FALSE(takeoff_reproduced(line, line));
  EXPECT_NEAR(path_progress(line, line), 1.0, 1e-12);
  EXPECT_NEAR(path_progress(std::vector<State4>(line.rbegin(), line.rend()), line), 0.0, 1e-12);
}

// Tests that a rollout that skips a detour of the demonstration still gets the arc length it
// flies along the rest of the path, but not the detour's.
TEST_F(PathMetricsTest, SkippedDetourCostsItsLength) {
  std::vector<State4> path, straight;
  for (int i = 0; i <= 30; ++i) path.emplace_back(0.1 * i, 0.0, 1.0, 0.0);
  for (int i = 1; i <= 20; ++i) path.emplace_back(3.0, 0.1 * i, 1.0, 0.0);  // 2 m out
  for (int i = 19; i >= 0; --i) path.emplace_back(3.0, 0.1 * i, 1.0, 0.0);  // 2 m back
  for (int i = 31; i <= 100; ++i) path.emplace_back(0.1 * i, 0.0, 1.0, 0.0);
  for (int i = 0; i <= 100; ++i) straight.emplace_back(0.1 * i, 0.0, 1.0, 0.0);
  const double progress = path_progress(straight, path);
  EXPECT_NEAR(progress, 10.0 / 14.0, 0.05);  // 10 m of 14 m
}

// Tests that a brief excursion does not throw the laps away: a rollout that flies the laps
// but dips 0.45 m (off the laps, onto the descent) towards the demonstrated landing spot each time
// it passes over it (where the path descends at its end) keeps its progress, while a rollout that
// flies straight to the landing spot and lands there skips the laps and scores low.
TEST_F(PathMetricsTest, ADipOverTheLandingSpotKeepsTheLaps) {
  CircleFlight c;
  c.laps = 2.3;
  c.land = false;
  std::vector<State4> dipping = fly(c);
  const double end_theta = -2.0 * 2.0 * std::numbers::pi;  // the demonstration lands at 2 laps
  for (State4& s : dipping) {
    const double theta = std::atan2(s.y(), s.x());
    const double d = std::abs(wrap_angle(theta - end_theta)) * kRadius;
    if (s.z() >= kCruiseZ - 1e-9 && d < 0.3) s.z() -= 0.45 * (1.0 - d / 0.3);
  }
  EXPECT_GT(path_progress(dipping, demo_.state), 0.9);
  // Take off, fly the shortest way to the landing spot at cruise altitude, land.
  std::vector<State4> shortcut;
  for (const State4& s : fly({.laps = 0.0})) shortcut.push_back(s);
  EXPECT_LT(path_progress(shortcut, demo_.state), 0.2);
}

// Tests that bad input is refused with the field or function named.
TEST_F(PathMetricsTest, RefusesBadInput) {
  PathMetricOptions o;
  o.on_path_m = 0.0;
  EXPECT_THROW(
      {
        try {
          o.validate();
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("on_path_m"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  o = {};
  o.phase_fraction = 1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_THROW(path_progress({}, demo_.state), std::invalid_argument);
  EXPECT_THROW(stuck_fraction(demo_.state, 0.0), std::invalid_argument);
  EXPECT_THROW(stuck_fraction({}, 0.1), std::invalid_argument);
}

// Tests that evaluate_policy reports the new metrics per demonstration and over all.
TEST_F(PathMetricsTest, EvaluatePolicyReportsPerDemonstration) {
  class Stay : public VelocityPolicy {
   public:
    Velocity4 command(const State4&) override { return Velocity4::Zero(); }
  } stay;
  KinematicPlant plant;
  RolloutOptions o;
  o.seeds = 2;
  Demonstration flat;
  flat.dt_s = kDt;
  for (int i = 0; i < 100; ++i) flat.state.emplace_back(0.05 * i, 0.0, 1.0, 0.0);
  for (std::size_t t = 0; t + 1 < flat.state.size(); ++t)
    flat.action.push_back(flat.executed_velocity(t));
  const std::vector<Demonstration> demos{demo_, flat};
  const PolicyMetrics m = evaluate_policy(lattice_, stay, plant, demos, o);
  ASSERT_EQ(m.per_demo.size(), 2u);
  EXPECT_EQ(m.per_demo[0].rollouts, 2u);
  EXPECT_LT(m.progress, 0.05);
  EXPECT_NEAR(m.stuck_fraction, 1.0, 1e-12);
  EXPECT_NEAR(m.takeoff_rate, 0.0, 1e-12);              // demo 0 takes off, the rollouts do not
  EXPECT_TRUE(std::isnan(m.per_demo[1].takeoff_rate));  // demo 1 has no take-off
  EXPECT_NEAR(m.symmetric, 0.5 * (m.to_path + m.coverage), 1e-12);
  EXPECT_NEAR(m.deviation, m.to_path, 1e-12);
}

}  // namespace
}  // namespace dvpf::core
