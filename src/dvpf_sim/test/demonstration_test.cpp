// Tests of the demonstration CSV format shared with the learner.
#include "dvpf/sim/demonstration.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"
#include "dvpf/sim/sim_time.hpp"
#include "dvpf/testing/temp_dir.hpp"

namespace dvpf::sim {
namespace {

// Tests the exact bytes: header, t "%.9f" and the rest "%.17g" (dvpf_io's one writer), yaw
// wrapped to [-pi, pi), no "-0".
TEST(DemonstrationTest, WritesExactFormat) {
  Demonstration d;
  d.samples.push_back(DemoSample{0.0, Eigen::Vector3d(1.0, -2.5, 0.75), 3.5,
                                 VelocityCommand{Eigen::Vector3d(0.1, -1e-9, 1.25), -0.5}});
  d.samples.push_back(DemoSample{0.02, Eigen::Vector3d(0.0, 0.0, 0.0), kPi,
                                 VelocityCommand{Eigen::Vector3d(-0.0, 0.0, 0.0), -0.0}});
  std::ostringstream os;
  write_demonstration_csv(d, os);
  EXPECT_EQ(os.str(),
            "t,x,y,z,yaw,vx,vy,vz,yaw_rate\n"
            "0.000000000,1,-2.5,0.75,-2.7831853071795862,0.10000000000000001,-1.0000000000000001e-"
            "09,1.25,-0.5\n"
            "0.020000000,0,0,0,-3.1415926535897931,0,0,0,0\n");
}

// Tests that a written file reads back, and that bad files name the file and line.
TEST(DemonstrationTest, RoundTripAndBadFiles) {
  Demonstration d;
  d.samples.push_back(DemoSample{0.5, Eigen::Vector3d(1, 2, 0.5), 0.25,
                                 VelocityCommand{Eigen::Vector3d(0.5, 0, 0), 0.1}});
  const dvpf::testing::TempDir tmp("dvpf_sim_demo_test");
  const auto path = tmp / "demo.csv";
  save_demonstration_csv(d, path);
  const auto rows = load_demonstration_csv(path);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(rows[0].yaw_rad, 0.25, 1e-9);
  EXPECT_NEAR(rows[0].command.yaw_rate_radps, 0.1, 1e-9);
  {
    std::ofstream out(path);
    out << "t,x,y\n";
  }
  EXPECT_THROW(load_demonstration_csv(path), FileFormatError);
  {
    std::ofstream out(path);
    out << "t,x,y,z,yaw,vx,vy,vz,yaw_rate\n0,1,2\n";
  }
  try {
    load_demonstration_csv(path);
    FAIL();
  } catch (const FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dvpf::sim
