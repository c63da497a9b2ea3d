// Loads every real mocap flight as it is (read from ../shared/data/real_flights, never copied).
#include <filesystem>

#include <gtest/gtest.h>

#include "dvpf/io/demonstration_csv.hpp"

namespace dvpf::io {
namespace {

const std::filesystem::path kDir = DVPF_REAL_FLIGHTS_DIR;

// Tests that every CSV in the real-flight folder loads and resamples to about 16 Hz.
TEST(RealFlightsTest, EveryFlightLoads) {
  if (!std::filesystem::is_directory(kDir)) {
    GTEST_SKIP() << "real flights not found at " << kDir.string()
                 << " (../shared/data/real_flights next to the repository); skipping";
  }
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kDir)) {
    if (entry.path().extension() != ".csv") continue;
    ++files;
    const RawTrajectory raw = read_demonstration_csv(entry.path());
    EXPECT_GT(raw.t_s.size(), 1000u) << entry.path();
    const double rate_hz =
        static_cast<double>(raw.t_s.size() - 1) / (raw.t_s.back() - raw.t_s.front());
    EXPECT_NEAR(rate_hz, 322.0, 2.0) << entry.path();
    const core::Demonstration d = resample(raw, {});
    d.validate();
    EXPECT_NEAR(static_cast<double>(d.steps()), (raw.t_s.back() - raw.t_s.front()) / 0.0625, 1.0);
    for (const core::Velocity4& a : d.action) {
      EXPECT_LT(a.head<3>().norm(), 4.0) << entry.path() << ": implausible speed";
    }
  }
  EXPECT_GE(files, 5);
}

}  // namespace
}  // namespace dvpf::io
