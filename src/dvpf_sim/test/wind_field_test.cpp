// Tests of the fan wind field.
#include "dvpf/sim/wind_field.hpp"

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"
#include "dvpf/sim/sim_time.hpp"
#include "dvpf/sim/simulator.hpp"

namespace dvpf::sim {
namespace {

Fan test_fan() {
  Fan f;
  f.p_W_m = Eigen::Vector3d(-3.0, 0.0, 1.0);
  f.direction_W = Eigen::Vector3d::UnitX();
  f.speed_mps = 6.0;
  f.nozzle_radius_m = 0.5;
  return f;
}

// Tests the jet's shape: along the axis, decaying with distance and radius, none behind.
TEST(WindFieldTest, JetPointsAlongAxisAndDecays) {
  const Fan f = test_fan();
  const Eigen::Vector3d near = WindField::steady_velocity_W_mps(f, {-2.5, 0.0, 1.0});
  const Eigen::Vector3d far = WindField::steady_velocity_W_mps(f, {0.0, 0.0, 1.0});
  const Eigen::Vector3d side = WindField::steady_velocity_W_mps(f, {0.0, 1.5, 1.0});
  EXPECT_GT(near.x(), far.x());
  EXPECT_GT(far.x(), side.x());
  EXPECT_NEAR(near.y(), 0.0, 1e-12);
  EXPECT_LE(near.x(), f.speed_mps);
  EXPECT_EQ(WindField::steady_velocity_W_mps(f, {-3.5, 0.0, 1.0}), Eigen::Vector3d::Zero());
  EXPECT_EQ(WindField::steady_velocity_W_mps(f, {20.0, 0.0, 1.0}), Eigen::Vector3d::Zero());
}

// Tests that gusts vary the wind in time, reproducibly for a seed.
TEST(WindFieldTest, GustsAreSeeded) {
  WindField a({test_fan()}, 1), b({test_fan()}, 1), c({test_fan()}, 2);
  const Eigen::Vector3d p(0.0, 0.0, 1.0);
  double min_x = 1e9, max_x = -1e9;
  for (int k = 0; k < 2000; ++k) {
    a.advance(0.01);
    b.advance(0.01);
    c.advance(0.01);
    EXPECT_EQ(a.velocity_W_mps(p), b.velocity_W_mps(p));
    min_x = std::min(min_x, a.velocity_W_mps(p).x());
    max_x = std::max(max_x, a.velocity_W_mps(p).x());
  }
  EXPECT_NE(a.velocity_W_mps(p), c.velocity_W_mps(p));
  EXPECT_GT(max_x - min_x, 0.2 * WindField::steady_velocity_W_mps(test_fan(), p).x());
}

// Tests that a fan displaces a hovering vehicle measurably (> 3 cm) downwind.
TEST(WindFieldTest, FanPushesHoveringVehicleDownwind) {
  SimulatorConfig c;
  c.initial_p_W_m = Eigen::Vector3d(-1.5, 0.0, 1.0);
  c.start_hovering = true;
  c.world.fans.push_back(test_fan());
  Simulator sim(c);
  double max_dx = 0.0;
  for (int k = 0; k < 500; ++k) {
    sim.step(10'000'000);
    max_dx = std::max(max_dx, sim.true_state().p_W_m.x() + 1.5);
  }
  EXPECT_GT(max_dx, 0.03);
  EXPECT_GT(sim.wind_at_vehicle_W_mps().x(), 0.5);
}

// Tests that invalid fans are rejected with the field named.
TEST(WindFieldTest, RejectsInvalidFan) {
  Fan f = test_fan();
  f.direction_W.setZero();
  EXPECT_THROW(WindField({f}, 0), SimError);
  f = test_fan();
  f.speed_mps = -1.0;
  try {
    WindField w({f}, 0);
    FAIL();
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("fans[0]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("speed_mps"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dvpf::sim
