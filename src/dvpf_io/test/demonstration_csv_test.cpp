#include "dvpf/io/demonstration_csv.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/io_error.hpp"
#include "dvpf/testing/temp_dir.hpp"

namespace dvpf::io {
namespace {

constexpr double kTol = 1e-12;

// Returns the IoError message of parsing `text`, or "" when it parses.
std::string parse_error(const std::string& text) {
  try {
    parse_demonstration_csv(text, "demo.csv");
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

struct BadCase {
  const char* what;
  const char* csv;
  const char* error_regex;
};

// Tests that every malformed input is rejected with a message naming file, line and column.
TEST(DemonstrationCsvTest, RejectsMalformedInputsWithLocation) {
  const std::vector<BadCase> cases = {
      {"empty file", "", R"(demo\.csv: empty file)"},
      {"only comments", "# nothing\n\n", R"(demo\.csv: empty file)"},
      {"header only", "t,x,y,z,yaw\n", R"(demo\.csv: no data rows)"},
      {"one row", "t,x,y,z,yaw\n0,0,0,0,0\n", R"(only one data row)"},
      {"missing x", "t,y,z,yaw\n0,0,0,0\n", R"(demo\.csv:1: missing required column\(s\): x$)"},
      {"missing time", "x,y,z,yaw\n0,0,0,0\n",
       R"(missing required column\(s\): t \(or t_s, t_est_s\))"},
      {"missing several", "t,x\n0,0\n", R"(missing required column\(s\): y, z, yaw)"},
      {"duplicate time aliases", "t,t_s,x,y,z,yaw\n0,0,0,0,0,0\n",
       R"(demo\.csv:1:2 \(t_s\): duplicate column)"},
      {"NaN", "t,x,y,z,yaw\n0,0,0,0,0\n0.1,nan,0,0,0\n",
       R"(demo\.csv:3:2 \(x\): non-finite value 'nan')"},
      {"Inf", "t,x,y,z,yaw\n0,0,0,0,0\n0.1,0,0,-inf,0\n",
       R"(demo\.csv:3:4 \(z\): non-finite value '-inf')"},
      {"malformed number", "t,x,y,z,yaw\n0,0,0,0,0\n0.1,0.1.2,0,0,0\n",
       R"(demo\.csv:3:2 \(x\): malformed number '0\.1\.2')"},
      {"letters", "t,x,y,z,yaw\n0,0,abc,0,0\n0.1,0,0,0,0\n",
       R"(demo\.csv:2:3 \(y\): malformed number 'abc')"},
      {"empty field", "t,x,y,z,yaw\n0,0,0,,0\n0.1,0,0,0,0\n",
       R"(demo\.csv:2:4 \(z\): empty field)"},
      {"overflow", "t,x,y,z,yaw\n0,1e999,0,0,0\n0.1,0,0,0,0\n", R"(\(x\): number out of range)"},
      {"too few fields", "t,x,y,z,yaw\n0,0,0,0\n", R"(demo\.csv:2: expected 5 fields .* got 4)"},
      {"too many fields", "t,x,y,z,yaw\n0,0,0,0,0,7\n",
       R"(demo\.csv:2: expected 5 fields .* got 6)"},
      {"repeated time", "t,x,y,z,yaw\n0,0,0,0,0\n0,1,0,0,0\n",
       R"(demo\.csv:3:1 \(t\): time not strictly increasing: 0 after 0)"},
      {"decreasing time", "t_s,x,y,z,yaw\n0,0,0,0,0\n1,0,0,0,0\n\n0.5,0,0,0,0\n",
       R"(demo\.csv:5:1 \(t_s\): time not strictly increasing: 0\.5 after 1)"},
  };
  for (const BadCase& c : cases) {
    const std::string error = parse_error(c.csv);
    EXPECT_TRUE(std::regex_search(error, std::regex(c.error_regex)))
        << c.what << ": got '" << error << "', expected /" << c.error_regex << "/";
  }
}

// Tests that columns are found by name in any order, aliases and case work, and extra
// columns (even non-numeric ones) are ignored.
TEST(DemonstrationCsvTest, FindsColumnsByNameInAnyOrder) {
  const std::string csv =
      "# a comment\r\n"
      " YAW , k, label ,Z, T_EST_S ,y,x\r\n"
      "0.5,0,first,1.0,0.0,2.0,3.0\r\n"
      "\r\n"
      "0.6,1,second,1.5,0.25,2.5,3.5\r\n";
  const RawTrajectory raw = parse_demonstration_csv(csv, "s");
  ASSERT_EQ(raw.t_s.size(), 2u);
  EXPECT_FALSE(raw.has_command());
  EXPECT_DOUBLE_EQ(raw.t_s[1], 0.25);
  EXPECT_TRUE(raw.state[0].isApprox(core::State4(3.0, 2.0, 1.0, 0.5)));
  EXPECT_TRUE(raw.state[1].isApprox(core::State4(3.5, 2.5, 1.5, 0.6)));
}

// Tests that each time alias is accepted.
TEST(DemonstrationCsvTest, AcceptsEveryTimeAlias) {
  for (const char* name : {"t", "t_s", "t_est_s"}) {
    const std::string csv = std::string(name) + ",x,y,z,yaw\n0,0,0,0,0\n1,1,0,0,0\n";
    EXPECT_EQ(parse_demonstration_csv(csv, "s").t_s.size(), 2u) << name;
  }
}

// Tests that commanded velocity columns are read when all four are present.
TEST(DemonstrationCsvTest, ReadsCommandedVelocity) {
  const RawTrajectory raw = parse_demonstration_csv(
      "t,x,y,z,yaw,vx,vy,vz,yaw_rate\n0,0,0,0,0,1,2,3,4\n1,1,0,0,0,5,6,7,8\n", "s");
  ASSERT_TRUE(raw.has_command());
  EXPECT_TRUE(raw.command[1].isApprox(core::Velocity4(5, 6, 7, 8)));
}

// Tests that a partly commanded file takes the executed velocity for the absent components.
TEST(DemonstrationCsvTest, FillsAbsentCommandComponentsWithExecutedVelocity) {
  const RawTrajectory raw = parse_demonstration_csv(
      "t,x,y,z,yaw,vx,vz\n0,0,0,0,0,9,8\n0.5,1,2,3,0.5,9,8\n1,2,4,6,1,9,8\n", "s");
  EXPECT_EQ(raw.commanded, (std::array<bool, 4>{true, false, true, false}));
  CsvImportOptions opt;
  opt.dt_s = 0.5;
  const core::Demonstration d = resample(raw, opt);
  ASSERT_EQ(d.action.size(), 2u);
  EXPECT_TRUE(d.action[0].isApprox(core::Velocity4(9, 4, 8, 1))) << d.action[0].transpose();
}

// Tests that yaw is unwrapped across the +-pi seam in both directions.
TEST(DemonstrationCsvTest, UnwrapsYaw) {
  std::vector<double> yaw = {3.0, -3.0, -2.9, 3.1, 0.0};
  unwrap_angles(yaw);
  EXPECT_NEAR(yaw[1], -3.0 + core::kTwoPi, kTol);
  EXPECT_NEAR(yaw[2], -2.9 + core::kTwoPi, kTol);
  EXPECT_NEAR(yaw[3], 3.1, kTol);
  EXPECT_NEAR(yaw[4], 0.0, kTol);  // a jump of -3.1 stays a jump of -3.1
  for (std::size_t i = 1; i < yaw.size(); ++i) {
    EXPECT_LE(std::abs(yaw[i] - yaw[i - 1]), core::kPi);
  }
  // Several full turns accumulate.
  std::vector<double> spin;
  for (int k = 0; k < 100; ++k) spin.push_back(core::wrap_angle(0.3 * k));
  unwrap_angles(spin);
  EXPECT_NEAR(spin.back(), 0.3 * 99, 1e-9);
}

// Tests that resampling interpolates positions and unwrapped yaw linearly and that the
// executed velocity is the action when no command is given.
TEST(DemonstrationCsvTest, ResamplesLinearlyWithExecutedVelocity) {
  // x = 2 t, yaw passes through pi at t = 0.5 turning at 1 rad/s, irregular sample times.
  std::string csv = "t,x,y,z,yaw\n";
  const std::vector<double> times = {0.0, 0.03, 0.11, 0.2, 0.37, 0.5, 0.61, 0.8, 0.93, 1.01};
  for (double t : times) {
    csv += std::to_string(t) + "," + std::to_string(2.0 * t) + ",1,0.5," +
           std::to_string(core::wrap_angle(core::kPi - 0.5 + t)) + "\n";
  }
  CsvImportOptions opt;
  opt.dt_s = 0.25;
  const core::Demonstration d = resample(parse_demonstration_csv(csv, "s"), opt);
  ASSERT_EQ(d.state.size(), 5u);  // t = 0, 0.25, 0.5, 0.75, 1.0
  ASSERT_EQ(d.action.size(), 4u);
  EXPECT_DOUBLE_EQ(d.dt_s, 0.25);
  for (std::size_t k = 0; k < d.state.size(); ++k) {
    const double t = 0.25 * static_cast<double>(k);
    EXPECT_NEAR(d.state[k][0], 2.0 * t, 1e-6) << k;
    EXPECT_NEAR(d.state[k][1], 1.0, 1e-12);
    // Unwrapped: continuous through pi, not jumping by 2 pi.
    EXPECT_NEAR(d.state[k][3], core::kPi - 0.5 + t, 1e-6) << k;
  }
  for (const core::Velocity4& a : d.action) {
    EXPECT_NEAR(a[0], 2.0, 1e-5);
    EXPECT_NEAR(a[1], 0.0, 1e-9);
    EXPECT_NEAR(a[3], 1.0, 1e-5);  // the yaw rate, not a 2 pi jump
  }
  d.validate();
}

// Tests that a trajectory of exactly K steps keeps its last sample and a shorter tail is cut.
TEST(DemonstrationCsvTest, ResampleGridEndsAtLastSample) {
  CsvImportOptions opt;
  opt.dt_s = 0.1;
  const std::string exact = "t,x,y,z,yaw\n0,0,0,0,0\n0.3,3,0,0,0\n";
  EXPECT_EQ(resample(parse_demonstration_csv(exact, "s"), opt).state.size(), 4u);
  const std::string tail = "t,x,y,z,yaw\n0,0,0,0,0\n0.35,3.5,0,0,0\n";
  const core::Demonstration d = resample(parse_demonstration_csv(tail, "s"), opt);
  ASSERT_EQ(d.state.size(), 4u);
  EXPECT_NEAR(d.state.back()[0], 3.0, 1e-9);
}

// Tests that commanded velocities are sampled zero-order-hold or averaged over the step.
TEST(DemonstrationCsvTest, SamplesCommandsZeroOrderHoldOrAverage) {
  // Command 1 on [0, 0.05), 3 on [0.05, 0.1), 5 on [0.1, 0.2) then 7 beyond.
  const std::string csv =
      "t,x,y,z,yaw,vx,vy,vz,yaw_rate\n"
      "0,0,0,0,0,1,0,0,0\n"
      "0.05,0,0,0,0,3,0,0,0\n"
      "0.1,0,0,0,0,5,0,0,0\n"
      "0.2,0,0,0,0,7,0,0,-1\n";
  const RawTrajectory raw = parse_demonstration_csv(csv, "s");
  CsvImportOptions opt;
  opt.dt_s = 0.1;
  const core::Demonstration zoh = resample(raw, opt);
  ASSERT_EQ(zoh.action.size(), 2u);
  EXPECT_DOUBLE_EQ(zoh.action[0][0], 1.0);
  EXPECT_DOUBLE_EQ(zoh.action[1][0], 5.0);
  opt.command_sampling = CommandSampling::kStepAverage;
  const core::Demonstration avg = resample(raw, opt);
  EXPECT_NEAR(avg.action[0][0], 2.0, 1e-12);
  EXPECT_NEAR(avg.action[1][0], 5.0, 1e-12);
  EXPECT_NEAR(avg.action[1][3], 0.0, 1e-12);
}

// Tests that invalid steps and too-short trajectories are rejected naming the source.
TEST(DemonstrationCsvTest, RejectsBadStep) {
  const RawTrajectory raw = parse_demonstration_csv("t,x,y,z,yaw\n0,0,0,0,0\n1,0,0,0,0\n", "s.csv");
  for (double dt : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity(), 2.0}) {
    CsvImportOptions opt;
    opt.dt_s = dt;
    EXPECT_THROW(resample(raw, opt), IoError) << dt;
  }
}

// Tests that files load by path, are named after their stem, and a missing file names the path.
TEST(DemonstrationCsvTest, LoadsFilesAndNamesMissingOnes) {
  const dvpf::testing::TempDir dir("dvpf_io_test");
  const auto p = dir.write("flight_a.csv", "t,x,y,z,yaw\n0,0,0,0,0\n1,1,0,0,0\n");
  const core::Demonstration d = load_demonstration_csv(p, {});
  EXPECT_EQ(d.name, "flight_a");
  EXPECT_EQ(d.steps(), 16u);
  try {
    load_demonstration_csv(dir.path() / "nope.csv", {});
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.csv"), std::string::npos) << e.what();
  }
}

// Tests the resampling limit (a fuzz finding: a time of 1e303 overflowed the step count, and
// a span of 1e9 s would allocate gigabytes): a clear error naming the file, the limit just
// below it still resamples.
TEST(DemonstrationCsvTest, RefusesSpansAboveTheResamplingLimit) {
  for (const char* t : {"0.1e303", "1e9"}) {
    const RawTrajectory raw = parse_demonstration_csv(
        std::string("t,x,y,z,yaw\n0,0,0,1,0\n0.02,0,0,1,0\n") + t + ",0,0,1,0\n", "long.csv");
    try {
      resample(raw, {});
      FAIL() << "a span of " << t << " s was resampled";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("long.csv"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("more than the limit of 2000000 steps"),
                std::string::npos)
          << e.what();
    }
  }
  const double just_below = 0.0625 * static_cast<double>(kMaxResampledSteps);
  const RawTrajectory ok = parse_demonstration_csv(
      "t,x,y,z,yaw\n0,0,0,1,0\n" + std::to_string(just_below) + ",1,0,1,0\n", "ok.csv");
  EXPECT_EQ(resample(ok, {}).action.size(), kMaxResampledSteps);
}

// Tests that positions, angles and velocities above 1e6 are refused naming line and column (a
// finite 1.5e308 m overflowed the resampling to Inf: found by the csv fuzz target), that 1e6
// itself and epoch-sized times pass.
TEST(DemonstrationCsvTest, RefusesAbsurdMagnitudes) {
  const std::string e = parse_error("t,x,y,z,yaw\n0,0,0,1,0\n0.1,1.4951e308,0,1,0\n");
  EXPECT_NE(e.find("demo.csv:3:2 (x)"), std::string::npos) << e;
  EXPECT_NE(e.find("absurd magnitude '1.4951e308'"), std::string::npos) << e;
  EXPECT_NE(parse_error("t,x,y,z,yaw,vx,vy,vz,yaw_rate\n0,0,0,1,0,0,0,0,-2e6\n1,0,0,1,0,0,0,0,0\n")
                .find("absurd magnitude"),
            std::string::npos);
  EXPECT_EQ(parse_error("t,x,y,z,yaw\n1765800000,1e6,0,1,0\n1765800001,-1e6,0,1,0\n"), "");
}

// Tests that a file above kMaxDemonstrationFileBytes is refused before it is read, with the file
// and the limit named (a sparse file: no disk is used), and one just at the limit is read.
TEST(DemonstrationCsvTest, RefusesFilesAboveTheSizeLimit) {
  const dvpf::testing::TempDir tmp("dvpf_csv_limit");
  const std::filesystem::path& dir = tmp.path();
  const std::filesystem::path big = dir / "huge.csv";
  { std::ofstream(big) << "t,x,y,z,yaw\n0,0,0,1,0\n"; }
  std::filesystem::resize_file(big, kMaxDemonstrationFileBytes + 1);
  try {
    (void)read_demonstration_csv(big);
    FAIL() << "a file above the limit was read";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("huge.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("above the limit of 268435456 bytes"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)read_file(big, 100), IoError);
  std::filesystem::resize_file(big, 24);
  EXPECT_EQ(read_file(big, 24).size(), 24U);
}

}  // namespace
}  // namespace dvpf::io
