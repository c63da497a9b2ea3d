// Paper Table 2 on the real mocap flights circle_T0..T4: transition kernels, then the DVPF and
// vanilla QMDP-RCNN rewards learned on all five flights, each policy rolled out from start
// states near each flight's start on the kinematic plant.
// Reads ../shared/data/real_flights (never copied into the repository); skips when absent.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/io/demonstration_csv.hpp"
#include "dvpf/learner/evaluate_job.hpp"
#include "dvpf/learner/reward_job.hpp"
#include "dvpf/learner/transition_job.hpp"

namespace dvpf::learner {
namespace {

const std::filesystem::path kDir = DVPF_REAL_FLIGHTS_DIR;
// The targets (paper, real quadrotor without fans: 0.044 vs 0.238, 0.032 vs 0.183).
constexpr double kMaxDvpfDeviation = 0.05;
constexpr double kMinDeviationRatio = 4.0;

// The experiment's settings: every default of dvpf_learn (transition: lattice 34x34x21x16 =
// 388,416 cells, 16 Hz, 30 epochs; reward: 20 epochs per policy, gamma 0.95, temperature 1,
// lr 0.05; evaluate: 5 seeds per flight, 0.05 m start noise, kinematic plant bounded by the
// lattice), except the reward's optimiser and step selection below. About 12 s on the 2-core
// development machine (transition 2 s, reward 8 s, rollouts 0.3 s).
io::DvpfConfig table2_config() { return {}; }
// Reward: the defaults except plain SGD (R(s, .) stays zero-mean per state; with Adam every
// rollout converged to one sink) and cruise steps only (z >= 0.3 m and within 0.15 m of each
// flight's highest z; the landing descent made a sink at the landing spot).
RewardJobOptions table2_reward_options() {
  RewardJobOptions o;
  o.train.optimizer = core::RewardTrainOptions::Optimizer::kSgd;
  o.train.min_altitude_m = 0.3;
  o.train.cruise_band_m = 0.15;
  return o;
}
EvaluateJobOptions table2_evaluate_options() { return {}; }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Tests that DVPF reproduces the real circles within the Table 2 targets and beats vanilla.
TEST(Table2RealFlightsTest, DvpfBeatsVanillaOnRealCircles) {
  if (!std::filesystem::is_directory(kDir)) {
    GTEST_SKIP() << "real flights not found at " << kDir.string()
                 << " (../shared/data/real_flights next to the repository); skipping";
  }
  const io::DvpfConfig config = table2_config();
  std::vector<core::Demonstration> demos;
  for (int i = 0; i <= 4; ++i) {
    demos.push_back(io::load_demonstration_csv(kDir / ("circle_T" + std::to_string(i) + ".csv"),
                                               config.csv_options()));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const TransitionJobResult transition = learn_transitions(demos, config);
  const double t_transition = seconds_since(t0);
  const RewardJobOptions reward_options = table2_reward_options();
  const RewardJobResult reward = learn_rewards(demos, transition.model, reward_options);
  const double t_reward = seconds_since(t0) - t_transition;
  const core::Table2 table = evaluate_table2(reward.policy, demos, table2_evaluate_options());
  const double t_total = seconds_since(t0);
  std::cout << core::format_table2(table, "real circles T0-T4") << "lattice "
            << core::Lattice(config.lattice).describe() << ", " << table.dvpf.rollouts
            << " rollouts per policy; Table 1 all " << transition.table1.all << "; final loss dvpf "
            << reward.dvpf_final_loss << " vanilla " << reward.vanilla_final_loss
            << "\ntime: transition " << t_transition << " s, reward " << t_reward << " s, evaluate "
            << t_total - t_transition - t_reward << " s\n";
  // The symmetric deviation (also path -> rollout) shows whether the rollouts cover the circle
  // (a rollout that stays near the start scores well on the to-path metric alone).
  EvaluateJobOptions symmetric = table2_evaluate_options();
  symmetric.rollout.deviation = core::DeviationMetric::kSymmetric;
  const core::Table2 sym = evaluate_table2(reward.policy, demos, symmetric);
  std::cout << "symmetric deviation: dvpf " << sym.dvpf.deviation << ", vanilla "
            << sym.vanilla.deviation << "\n";
  EXPECT_EQ(table.dvpf.rollouts,
            5u * static_cast<std::size_t>(table2_evaluate_options().rollout.seeds));
  EXPECT_LE(table.dvpf.deviation, kMaxDvpfDeviation);
  EXPECT_LE(kMinDeviationRatio * table.dvpf.deviation, table.vanilla.deviation);
  EXPECT_LT(table.dvpf.max_accel, table.vanilla.max_accel);
}

}  // namespace
}  // namespace dvpf::learner
