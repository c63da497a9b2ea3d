// Paper Table 1 on the real mocap flights circle_T0..T4 (executed velocities as actions).
// Reads ../shared/data/real_flights (never copied into the repository); skips when absent.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/io/demonstration_csv.hpp"
#include "dvpf/learner/transition_job.hpp"

namespace dvpf::learner {
namespace {

const std::filesystem::path kDir = DVPF_REAL_FLIGHTS_DIR;
// The paper reports 0.927 on its real quadrotor without fans; the target is 0.93.
constexpr double kTargetAllCosine = 0.93;

// Tests that the learned kernels reach the Table 1 target across all actions with the default
// configuration (lattice, 16 Hz step, 30 epochs, seed 1).
TEST(Table1RealFlightsTest, AcrossAllCosineMeetsTarget) {
  if (!std::filesystem::is_directory(kDir)) {
    GTEST_SKIP() << "real flights not found at " << kDir.string()
                 << " (../shared/data/real_flights next to the repository); skipping";
  }
  const io::DvpfConfig config;
  std::vector<core::Demonstration> demos;
  for (int i = 0; i <= 4; ++i) {
    demos.push_back(io::load_demonstration_csv(kDir / ("circle_T" + std::to_string(i) + ".csv"),
                                               config.csv_options()));
  }
  const auto start = std::chrono::steady_clock::now();
  const TransitionJobResult r = learn_transitions(demos, config);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << format_table1(r.table1) << "training samples " << r.training_samples
            << ", clamped states " << r.clamped_states << ", " << seconds << " s\n";
  EXPECT_GT(r.table1.samples, 4000u);
  EXPECT_GE(r.table1.all, kTargetAllCosine);
  // The horizontal actions dominate these flights and are learned well.
  for (int j = 0; j < 4; ++j) EXPECT_GT(r.table1.cosine[static_cast<std::size_t>(j)], 0.95);
}

}  // namespace
}  // namespace dvpf::learner
