// Tests of the whole-flight expert and the dataset's disturbance conditions.
#include "dvpf/sim/whole_flight_expert.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "dvpf/sim/dataset.hpp"
#include "dvpf/sim/error.hpp"
#include "dvpf/testing/temp_dir.hpp"

namespace dvpf::sim {
namespace {

Demonstration short_flight(std::uint64_t seed) {
  DatasetOptions o;
  o.whole_flight.manoeuvre_s = 12.0;
  return fly_condition_flight(o, *disturbance_condition("clean"), seed);
}

// Tests that a whole flight has every phase: take-off and transits under position hold (zero
// command while the vehicle moves), a manoeuvre of velocity commands, and a landing.
TEST(WholeFlightExpertTest, FliesEveryPhase) {
  const Demonstration d = short_flight(3);
  ASSERT_TRUE(d.completed);
  EXPECT_FALSE(d.collided);
  ASSERT_GT(d.samples.size(), 1500u);
  EXPECT_LT(d.samples.front().p_W_m.z(), 0.05);
  EXPECT_LT(d.samples.back().p_W_m.z(), 0.05);
  int climbing_uncommanded = 0, transit_uncommanded = 0, commanded = 0;
  double max_z = 0.0, max_xy = 0.0;
  for (std::size_t k = 10; k < d.samples.size(); ++k) {
    const DemoSample& a = d.samples[k - 10];
    const DemoSample& b = d.samples[k];
    const Eigen::Vector3d v = (b.p_W_m - a.p_W_m) / (b.t_s - a.t_s);
    const bool zero = b.command.v_W_mps.norm() == 0.0 && b.command.yaw_rate_radps == 0.0;
    if (zero && v.z() > 0.3) ++climbing_uncommanded;
    if (zero && v.head<2>().norm() > 0.2 && b.p_W_m.z() > 0.4) ++transit_uncommanded;
    if (!zero) ++commanded;
    max_z = std::max(max_z, b.p_W_m.z());
    max_xy = std::max(max_xy, b.p_W_m.head<2>().cwiseAbs().maxCoeff());
  }
  EXPECT_GT(climbing_uncommanded, 50);
  EXPECT_GT(transit_uncommanded, 50);
  EXPECT_GT(commanded, 1000);  // 12 s at 100 Hz, minus mocap dropouts
  EXPECT_LT(max_z, 1.9);
  EXPECT_LT(max_xy, 2.2);
}

// Tests that a flight is a function of its seed.
TEST(WholeFlightExpertTest, IsDeterministic) {
  const Demonstration a = short_flight(5), b = short_flight(5), c = short_flight(6);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    ASSERT_EQ(a.samples[k].p_W_m, b.samples[k].p_W_m) << k;
    ASSERT_EQ(a.samples[k].command.v_W_mps, b.samples[k].command.v_W_mps) << k;
  }
  EXPECT_FALSE(a.samples.size() == c.samples.size() &&
               a.samples.back().p_W_m == c.samples.back().p_W_m);
}

// Tests that bad parameters name the field.
TEST(WholeFlightExpertTest, RejectsBadParameters) {
  WholeFlightParams p;
  p.max_speed_mps = 0.1;
  try {
    p.validate();
    FAIL() << "no error";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("max_speed_mps"), std::string::npos) << e.what();
  }
}

// Tests that the dataset writes the condition flights with their condition in the manifest,
// refuses an unknown condition and leaves the paper's sets out when asked for none.
TEST(WholeFlightExpertTest, DatasetWritesConditionFlights) {
  const dvpf::testing::TempDir tmp("dvpf_whole_flight");
  const std::filesystem::path dir = tmp / "dataset";
  DatasetOptions o;
  o.seed = 2;
  o.small = true;
  o.goal_demos = 0;
  o.circle_flights = 0;
  o.conditions = {"push"};
  o.flights_per_condition = 1;
  const DatasetSummary s = generate_dataset(o, dir);
  ASSERT_EQ(s.entries.size(), 1u);
  EXPECT_EQ(s.entries[0].file, "demos/push_000.csv");
  EXPECT_EQ(s.entries[0].kind, "whole_flight");
  EXPECT_TRUE(std::filesystem::exists(dir / "demos/push_000.csv"));
  std::ifstream in(dir / "manifest.yaml");
  std::stringstream manifest;
  manifest << in.rdbuf();
  EXPECT_NE(manifest.str().find("kind: whole_flight"), std::string::npos) << manifest.str();
  EXPECT_NE(manifest.str().find("condition: push}"), std::string::npos) << manifest.str();
  o.conditions = {"bogus"};
  EXPECT_THROW(generate_dataset(o, dir), SimError);
}

}  // namespace
}  // namespace dvpf::sim
