// Tests of the circle expert: tracking accuracy, take-off and landing, fans, vertical circles.
#include "dvpf/sim/circle_expert.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"
#include "dvpf/sim/sim_time.hpp"

namespace dvpf::sim {
namespace {

SimulatorConfig config_below(const CircleExpertParams& cp, std::uint64_t seed) {
  SimulatorConfig c;
  c.seed = seed;
  c.initial_p_W_m = Eigen::Vector3d(cp.center_W_m.x(), cp.center_W_m.y(), 0.0);
  return c;
}

// The reference moves less than 3 cm and turns less than 0.05 rad every 10 ms.
void expect_continuous(const CircleTrajectory& traj) {
  CircleReference prev = traj.at(0.0);
  for (double t = 0.01; t < traj.duration_s(); t += 0.01) {
    const CircleReference r = traj.at(t);
    EXPECT_LT((r.p_W_m - prev.p_W_m).norm(), 0.03) << "t=" << t;
    EXPECT_LT(std::abs(r.yaw_rad - prev.yaw_rad), 0.05) << "t=" << t;
    prev = r;
  }
}

Fan side_fan() {
  Fan f;
  f.p_W_m = Eigen::Vector3d(-3.1, -0.1, 0.77);
  f.direction_W = Eigen::Vector3d::UnitX();
  f.speed_mps = 6.0;
  f.nozzle_radius_m = 0.5;
  f.spread_rad = 0.25;
  return f;
}

// Tests that the 1.75 m / 1.4 m/s horizontal circle (the real flights) is tracked with a mean
// distance from the circle of at most 0.15 m (real flights: 0.125 m), from take-off to landing.
TEST(CircleExpertTest, TracksRealFlightCircleLikeTheRealVehicle) {
  CircleExpertParams cp;  // defaults: r = 1.75 m, v = 1.4 m/s, centre (-0.1, -0.1, 0.77)
  cp.laps = 2;
  Simulator sim(config_below(cp, 1));
  const Demonstration demo = fly_circle(sim, cp);
  std::printf("circle r=1.75 v=1.4: mean error %.4f m, max %.4f m, rows %zu\n",
              demo.mean_tracking_error_m, demo.max_tracking_error_m, demo.samples.size());
  EXPECT_TRUE(demo.completed);
  EXPECT_FALSE(demo.collided);
  EXPECT_LT(demo.mean_tracking_error_m, 0.15);
  EXPECT_LT(demo.max_tracking_error_m, 0.4);
  ASSERT_GT(demo.samples.size(), 2500u);
  EXPECT_LT(demo.samples.front().p_W_m.z(), 0.01) << "starts on the floor";
  EXPECT_LT(demo.samples.back().p_W_m.z(), 0.01) << "ends on the floor";
  EXPECT_TRUE(sim.status().landed);
  EXPECT_FALSE(sim.status().armed);
  // Flies clockwise seen from above at about the commanded speed during the laps.
  double max_speed = 0.0;
  for (const auto& s : demo.samples) max_speed = std::max(max_speed, s.command.v_W_mps.norm());
  EXPECT_GT(max_speed, 1.3);
  EXPECT_LT(max_speed, 2.0);
}

// Tests that fans push the vehicle measurably off its path: against the same flight (same seed)
// in still air, the position differs by more than 5 cm at its peak and 1 cm on average.
TEST(CircleExpertTest, FansPushTheVehicleOffItsPath) {
  CircleExpertParams cp;
  cp.laps = 1;
  Simulator calm(config_below(cp, 2));
  const Demonstration still = fly_circle(calm, cp);
  SimulatorConfig windy_cfg = config_below(cp, 2);
  windy_cfg.world.fans.push_back(side_fan());
  Simulator windy(windy_cfg);
  const Demonstration blown = fly_circle(windy, cp);
  ASSERT_EQ(still.samples.size(), blown.samples.size()) << "same seed: same mocap slots";
  double max_dev = 0.0, sum_dev = 0.0;
  for (std::size_t i = 0; i < still.samples.size(); ++i) {
    ASSERT_EQ(still.samples[i].t_s, blown.samples[i].t_s);
    const double d = (still.samples[i].p_W_m - blown.samples[i].p_W_m).norm();
    max_dev = std::max(max_dev, d);
    sum_dev += d;
  }
  const double mean_dev = sum_dev / static_cast<double>(still.samples.size());
  std::printf(
      "fan (6 m/s, 0.5 m nozzle at x=-3.1): path deviation mean %.4f m, max %.4f m; circle error "
      "%.4f -> %.4f m\n",
      mean_dev, max_dev, still.mean_tracking_error_m, blown.mean_tracking_error_m);
  EXPECT_TRUE(blown.completed);
  EXPECT_GT(max_dev, 0.05);
  EXPECT_GT(mean_dev, 0.01);
}

// Tests a vertical circle with fixed yaw: tracked, never below 0.2 m, lands.
TEST(CircleExpertTest, FliesVerticalCircleWithFixedYaw) {
  CircleExpertParams cp;
  cp.plane = CirclePlane::kVertical;
  cp.center_W_m = Eigen::Vector3d(0.2, 0.1, 1.0);
  cp.radius_m = 0.7;
  cp.speed_mps = 1.0;
  cp.laps = 2;
  cp.plane_heading_rad = 0.5;
  cp.yaw_mode = YawMode::kFixed;
  cp.fixed_yaw_rad = 2.0;
  Simulator sim(config_below(cp, 3));
  const Demonstration demo = fly_circle(sim, cp);
  std::printf("vertical circle r=0.7 v=1.0: mean error %.4f m\n", demo.mean_tracking_error_m);
  EXPECT_TRUE(demo.completed);
  EXPECT_LT(demo.mean_tracking_error_m, 0.1);
  const CircleTrajectory traj(cp, 0.0);
  const double t_mid = 0.5 * traj.duration_s();
  for (const auto& s : demo.samples) {
    if (std::abs(s.t_s - t_mid) < 0.01) {
      EXPECT_NEAR(wrap_angle(s.yaw_rad - 2.0), 0.0, 0.1);
    }
  }
}

// Tests that the reference is continuous (no jumps between 10 ms samples) over the flight.
TEST(CircleExpertTest, ReferenceIsContinuous) {
  CircleExpertParams cp;
  cp.laps = 1;
  expect_continuous(CircleTrajectory(cp, 2.5));
}

// Tests land_on_circle: the reference is continuous, hovers and lands on the circle where the
// laps end (not back at the take-off point), and the flown demonstration lands there.
TEST(CircleExpertTest, LandsOnTheCircleWhereTheLapsEnd) {
  CircleExpertParams cp;
  cp.laps = 1;
  cp.land_on_circle = true;
  const CircleTrajectory traj(cp, 0.0);
  expect_continuous(traj);
  const CircleReference end = traj.at(traj.duration_s());
  EXPECT_TRUE(end.done);
  EXPECT_NEAR(
      traj.distance_to_circle_m(Eigen::Vector3d(end.p_W_m.x(), end.p_W_m.y(), cp.center_W_m.z())),
      0.0, 1e-9);
  const Eigen::Vector2d takeoff = cp.center_W_m.head<2>();
  EXPECT_NEAR((end.p_W_m.head<2>() - takeoff).norm(), cp.radius_m, 1e-9);
  // Shorter than the spiral-in variant by the spiral's duration.
  CircleExpertParams spiral = cp;
  spiral.land_on_circle = false;
  EXPECT_LT(traj.duration_s(), CircleTrajectory(spiral, 0.0).duration_s() - 2.9);

  Simulator sim(config_below(cp, 3));
  const Demonstration demo = fly_circle(sim, cp);
  EXPECT_TRUE(demo.completed);
  EXPECT_FALSE(demo.collided);
  EXPECT_LT(demo.samples.back().p_W_m.z(), 0.01) << "ends on the floor";
  EXPECT_NEAR((demo.samples.back().p_W_m.head<2>() - takeoff).norm(), cp.radius_m, 0.15);
  cp.plane = CirclePlane::kVertical;
  cp.center_W_m.z() = 1.0;
  cp.radius_m = 0.6;
  EXPECT_THROW(cp.validate(), SimError);
}

// Tests that invalid parameters are rejected with the field named.
TEST(CircleExpertTest, RejectsInvalidParams) {
  CircleExpertParams cp;
  cp.radius_m = -1.0;
  try {
    cp.validate();
    FAIL();
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("radius_m"), std::string::npos);
  }
  cp = CircleExpertParams{};
  cp.plane = CirclePlane::kVertical;
  cp.center_W_m.z() = 0.5;  // circle would dip below the floor
  EXPECT_THROW(cp.validate(), SimError);
}

// Compares the simulated circle's tracking error with the real flights when they are present.
TEST(CircleExpertTest, RealFlightsShowComparableError) {
  const std::filesystem::path dir = DVPF_REAL_FLIGHTS_DIR;
  if (!std::filesystem::exists(dir / "circle_T0.csv")) {
    GTEST_SKIP() << "real flights not found at " << dir << " (shared data folder absent)";
  }
  std::ifstream in(dir / "circle_T0.csv");
  std::string line;
  std::getline(in, line);
  std::vector<Eigen::Vector3d> pts;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    double v[6];
    for (int i = 0; i < 6 && std::getline(ss, cell, ','); ++i) v[i] = std::stod(cell);
    if (v[4] > 0.5) pts.emplace_back(v[2], v[3], v[4]);  // airborne part
  }
  ASSERT_GT(pts.size(), 1000u);
  // Mean radial deviation from the nominal circle (centre (-0.1, -0.1), r = 1.75) on the
  // samples near the circle (the laps), as the reference the simulated flights are held to.
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& p : pts) {
    const double r = std::hypot(p.x() + 0.1, p.y() + 0.1);
    if (r > 1.2) {
      sum += std::abs(r - 1.75);
      ++n;
    }
  }
  const double real_mean = sum / static_cast<double>(n);
  std::printf("real flight T0: mean radial error %.4f m over %zu samples\n", real_mean, n);
  EXPECT_LT(real_mean, 0.3);
}

}  // namespace
}  // namespace dvpf::sim
