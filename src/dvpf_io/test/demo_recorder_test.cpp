#include "dvpf/io/demo_recorder.hpp"

#include <unistd.h>
#include <filesystem>

#include <gtest/gtest.h>

#include "dvpf/io/demonstration_csv.hpp"
#include "dvpf/testing/temp_dir.hpp"

namespace dvpf::io {
namespace {

// Tests that the recorded file is a demonstration CSV that dvpf_io reads back exactly.
TEST(DemoRecorderTest, WritesReadableDemonstrationCsv) {
  const dvpf::testing::TempDir tmp("dvpf_demo_recorder");
  const auto path = tmp / "circle.csv";
  {
    DemoRecorder r(path);
    for (int k = 0; k < 10; ++k) {
      r.add(1'000'000'000 + k * 10'000'000, {0.1 * k, 0.2, 1.0, 3.0 + 0.1 * k},
            {1.0, 0.0, 0.0, 0.5});
    }
    EXPECT_FALSE(r.add(1'000'000'000, {0, 0, 0, 0}, {0, 0, 0, 0}));  // time not increasing
    EXPECT_EQ(r.rows(), 10U);
    EXPECT_EQ(r.skipped(), 1U);
  }
  const RawTrajectory raw = read_demonstration_csv(path);
  ASSERT_EQ(raw.t_s.size(), 10U);
  EXPECT_DOUBLE_EQ(raw.t_s[0], 0.0);
  EXPECT_NEAR(raw.t_s[9], 0.09, 1e-9);
  EXPECT_NEAR(raw.state[9][0], 0.9, 1e-12);
  EXPECT_TRUE(raw.has_command());
  EXPECT_DOUBLE_EQ(raw.command[3][3], 0.5);
}

}  // namespace
}  // namespace dvpf::io
