#include "dvpf/core/reward_learner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>

#include "dvpf/core/rollout.hpp"
#include "dvpf/testing/fixtures.hpp"
#include "test_util.hpp"

namespace dvpf::core {
namespace {

// A synthetic horizontal circle like the real flights (dvpf_testing's: radius 1.75 m around
// the origin, 1.4 m/s, z = 0.75 m, yaw tangent, 16 Hz; actions are the executed velocities).
Demonstration circle_demo(double laps, double phase0_rad = 0.0) {
  return dvpf::testing::circle_demonstration({.phase0_rad = phase0_rad, .laps = laps});
}

LatticeSpec circle_spec() {
  LatticeSpec spec;
  spec.x = {-2.5, 2.5, 21};  // 0.25 m cells
  spec.y = {-2.5, 2.5, 21};
  spec.z = {0.25, 1.25, 3};
  spec.yaw_bins = 8;
  return spec;
}

class RewardLearnerTest : public ::testing::Test {
 protected:
  Lattice lattice_{circle_spec()};
  ActionBasis basis_{ActionScale::from_lattice(lattice_, 1.0 / 16.0)};
  TransitionModel model_ = testing::axis_kernels(0.5, 0.0);
};

// Tests that dL/dR(s, a) = b(s) (y_a - beta_a) / tau matches central finite differences of the
// loss with V held fixed.
TEST_F(RewardLearnerTest, AnalyticGradientMatchesFiniteDifferences) {
  ValueIteration vi(lattice_, model_);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (auto& r : vi.reward()) r = u(rng);
  vi.solve(5);
  const SparseBelief b =
      SparseBelief::from_memberships(lattice_.memberships(State4(0.33, -0.71, 0.61, 1.3)));
  const Beta target = basis_.beta(Velocity4(0.8, -0.5, 0.1, 0.4));
  for (double tau : {1.0, 0.3}) {
    ActionValues dq{};
    qmdp_loss(vi.q(), lattice_.size(), b, target, tau, &dq);
    const float eps = 1e-2f;
    for (std::size_t i = 0; i < b.size(); ++i) {
      for (int a = 0; a < kNumActions; ++a) {
        const std::size_t s = b.index[i];
        vi.add_reward(s, a, eps);
        const double lp = qmdp_loss(vi.q(), lattice_.size(), b, target, tau);
        vi.add_reward(s, a, -2.0f * eps);
        const double lm = qmdp_loss(vi.q(), lattice_.size(), b, target, tau);
        vi.add_reward(s, a, eps);
        const double fd = (lp - lm) / (2.0 * static_cast<double>(eps));
        const double analytic = b.prob[i] * dq[static_cast<std::size_t>(a)];
        EXPECT_NEAR(analytic, fd, 1e-4 + 1e-3 * std::abs(fd)) << "cell " << s << " action " << a;
      }
    }
  }
}

// Tests the fixed-point gradient (implicit differentiation through value iteration) against
// central finite differences of the mean loss at the converged fixed point, on visited cells
// (direct and through V) and on cells no sample touches (only through V), with the soft
// backup; and that with gamma = 0 it equals the V-held-fixed gradient.
TEST(RewardLearnerFixedPointTest, GradientMatchesFiniteDifferencesAtTheFixedPoint) {
  LatticeSpec spec;
  spec.x = {0.0, 1.0, 6};
  spec.y = {0.0, 0.8, 5};
  spec.z = {0.0, 0.4, 3};
  spec.yaw_bins = 4;
  const Lattice lattice(spec);
  const ActionBasis basis(ActionScale::from_lattice(lattice, 0.1));
  const TransitionModel model = TransitionModel::random(21, 1.0);
  const std::size_t n = lattice.size();
  // A short demonstration through the middle of the lattice.
  Demonstration d;
  d.name = "line";
  d.dt_s = 0.1;
  for (int t = 0; t <= 12; ++t) {
    const double f = t / 12.0;
    d.state.emplace_back(0.1 + 0.7 * f, 0.2 + 0.4 * f, 0.1 + 0.2 * f, 0.3 + 2.0 * f);
  }
  for (std::size_t t = 0; t + 1 < d.state.size(); ++t) d.action.push_back(d.executed_velocity(t));
  const std::vector<Demonstration> demos{d};

  RewardTrainOptions options;
  options.gradient = RewardTrainOptions::Gradient::kFixedPoint;
  options.steps.min_window_speed_mps = 0.0;
  options.vi.gamma = 0.7;
  options.vi.soft_temperature = 0.5;
  options.vi.tolerance = 1e-7;
  options.vi.max_iterations = 2000;
  RewardLearner learner(lattice, model, basis, options);
  learner.add_demonstrations(demos);
  ASSERT_GT(learner.num_samples(), 5u);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  for (float& r : learner.planner().reward()) r = u(rng);
  learner.planner().solve();
  std::vector<float> grad(kNumActions * n);
  learner.fixed_point_gradient(grad, 300);

  std::vector<bool> visited(n, false);
  for (const auto& chunk : learner.chunks())
    for (const RewardSample& s : chunk)
      for (std::size_t cell : s.belief.index) visited[cell] = true;
  std::vector<std::size_t> cells;
  for (std::size_t s = 0; s < n && cells.size() < 4; s += 7) {
    if (visited[s]) cells.push_back(s);
  }
  // The four unvisited cells with the largest gradient (next to the path).
  std::vector<std::pair<float, std::size_t>> unvisited;
  for (std::size_t s = 0; s < n; ++s) {
    if (visited[s]) continue;
    float m = 0.0f;
    for (std::size_t a = 0; a < kNumActions; ++a) m = std::max(m, std::abs(grad[a * n + s]));
    unvisited.emplace_back(m, s);
  }
  std::sort(unvisited.rbegin(), unvisited.rend());
  for (std::size_t i = 0; i < 4 && i < unvisited.size(); ++i) cells.push_back(unvisited[i].second);
  ASSERT_EQ(cells.size(), 8u);
  const float eps = 2e-2f;
  double max_unvisited = 0.0;
  for (std::size_t s : cells) {
    for (int a = 0; a < kNumActions; a += 2) {
      const std::size_t k = static_cast<std::size_t>(a) * n + s;
      const float r0 = learner.planner().reward()[k];
      learner.planner().reward()[k] = r0 + eps;
      learner.planner().solve();
      const double lp = learner.mean_loss();
      learner.planner().reward()[k] = r0 - eps;
      learner.planner().solve();
      const double lm = learner.mean_loss();
      learner.planner().reward()[k] = r0;
      const double fd = (lp - lm) / (2.0 * static_cast<double>(eps));
      EXPECT_NEAR(grad[k], fd, 2e-5 + 2e-3 * std::abs(fd))
          << "cell " << s << (visited[s] ? " (visited)" : " (unvisited)") << " action " << a;
      if (!visited[s]) max_unvisited = std::max(max_unvisited, std::abs(fd));
    }
  }
  learner.planner().solve();
  // The gradient reaches cells no sample touches: the V-held-fixed gradient is zero there.
  EXPECT_GT(max_unvisited, 1e-4);

  // gamma = 0: V does not feed back into Q, the gradient is the V-held-fixed one.
  options.vi.gamma = 0.0;
  RewardLearner myopic(lattice, model, basis, options);
  myopic.add_demonstrations(demos);
  for (float& r : myopic.planner().reward()) r = u(rng);
  myopic.planner().solve();
  myopic.fixed_point_gradient(grad, 3);
  std::vector<double> held(kNumActions * n, 0.0);
  for (const auto& chunk : myopic.chunks()) {
    for (const RewardSample& sample : chunk) {
      ActionValues dq{};
      qmdp_loss(myopic.planner().q(), n, sample.belief, sample.target, 1.0, &dq);
      for (std::size_t i = 0; i < sample.belief.size(); ++i)
        for (std::size_t a = 0; a < kNumActions; ++a)
          held[a * n + sample.belief.index[i]] +=
              sample.belief.prob[i] * dq[a] / static_cast<double>(myopic.num_samples());
    }
  }
  for (std::size_t k = 0; k < held.size(); ++k) ASSERT_NEAR(grad[k], held[k], 1e-6) << k;
}

// Tests that with update_unvisited = false fixed-point training changes R only at states some
// sample's belief touches, and that with the default it also changes states no sample touches.
TEST(RewardLearnerFixedPointTest, VisitedOnlyLeavesOtherRewardsAtZero) {
  const Lattice lattice(circle_spec());
  const ActionBasis basis(ActionScale::from_lattice(lattice, 1.0 / 16.0));
  const std::size_t n = lattice.size();
  for (bool all : {false, true}) {
    RewardTrainOptions options;
    options.gradient = RewardTrainOptions::Gradient::kFixedPoint;
    options.epochs = 3;
    options.learning_rate = 0.5;
    options.vi.soft_temperature = 1.0;
    options.update_unvisited = all;
    RewardLearner learner(lattice, testing::axis_kernels(0.5, 0.0), basis, options);
    learner.add_demonstrations(std::vector<Demonstration>{circle_demo(0.5)});
    learner.train();
    std::vector<bool> visited(n, false);
    for (const auto& chunk : learner.chunks())
      for (const RewardSample& s : chunk)
        for (std::size_t cell : s.belief.index) visited[cell] = true;
    std::size_t changed_unvisited = 0, changed_visited = 0;
    for (std::size_t a = 0; a < kNumActions; ++a) {
      for (std::size_t s = 0; s < n; ++s) {
        if (learner.planner().reward()[a * n + s] == 0.0f) continue;
        ++(visited[s] ? changed_visited : changed_unvisited);
      }
    }
    EXPECT_GT(changed_visited, 0u);
    if (all) {
      EXPECT_GT(changed_unvisited, 0u);
    } else {
      EXPECT_EQ(changed_unvisited, 0u);
    }
  }
}

// Tests that fixed-point training lowers the mean loss at the fixed point (the loss the field
// is flown with) and is deterministic.
TEST(RewardLearnerFixedPointTest, TrainingLowersTheFixedPointLoss) {
  const Lattice lattice(circle_spec());
  const ActionBasis basis(ActionScale::from_lattice(lattice, 1.0 / 16.0));
  RewardTrainOptions options;
  options.gradient = RewardTrainOptions::Gradient::kFixedPoint;
  options.optimizer = RewardTrainOptions::Optimizer::kAdam;
  options.epochs = 30;
  options.vi.gamma = 0.9;
  options.vi.soft_temperature = 1.0;
  std::vector<std::vector<float>> q;
  for (int run = 0; run < 2; ++run) {
    RewardLearner learner(lattice, testing::axis_kernels(0.5, 0.0), basis, options);
    learner.add_demonstrations(std::vector<Demonstration>{circle_demo(1.0)});
    learner.planner().solve();
    const double before = learner.mean_loss();
    learner.train();
    EXPECT_LT(learner.mean_loss(), 0.8 * before);
    q.emplace_back(learner.planner().q().begin(), learner.planner().q().end());
  }
  EXPECT_EQ(q[0], q[1]);
}

// Tests that training lowers the loss, is deterministic for a seed, and reports progress.
TEST_F(RewardLearnerTest, TrainingLowersLossDeterministically) {
  const std::vector<Demonstration> demos{circle_demo(1.0)};
  RewardTrainOptions options;
  options.epochs = 4;
  options.chunk_steps = 32;
  std::vector<std::vector<float>> rewards;
  for (int run = 0; run < 2; ++run) {
    RewardLearner learner(lattice_, model_, basis_, options);
    learner.add_demonstrations(demos);
    const double before = learner.mean_loss();
    int calls = 0;
    const auto reports = learner.train([&](const RewardEpochReport&) { ++calls; });
    EXPECT_EQ(calls, 4);
    EXPECT_LT(reports.back().mean_loss, reports.front().mean_loss);
    EXPECT_LT(learner.mean_loss(), before);
    rewards.emplace_back(learner.planner().reward().begin(), learner.planner().reward().end());
  }
  EXPECT_EQ(rewards[0], rewards[1]);
}

// Tests the paper's Table 2 experiment on a synthetic circle: DVPF (soft targets, continuous
// field) reconstructs the demonstration with a lower deviation and lower accelerations than the
// vanilla QMDP-RCNN (one-hot targets, argmax, unit basis velocities).
TEST_F(RewardLearnerTest, CircleDvpfBeatsVanillaQmdp) {
  const std::vector<Demonstration> demos{circle_demo(2.0)};
  RewardTrainOptions options;
  options.epochs = 15;
  options.chunk_steps = 32;
  options.vi.gamma = 0.9;
  const SpeedModel speed = SpeedModel::fit(lattice_, basis_, demos);

  RewardLearner dvpf_learner(lattice_, model_, basis_, options);
  dvpf_learner.add_demonstrations(demos);
  dvpf_learner.train();
  options.target = RewardTrainOptions::Target::kOneHot;
  options.belief = RewardTrainOptions::BeliefSource::kNearestCell;  // discrete states
  RewardLearner vanilla_learner(lattice_, model_, basis_, options);
  vanilla_learner.add_demonstrations(demos);
  vanilla_learner.train();

  const auto copy_q = [](const RewardLearner& l) {
    return std::vector<float>(l.planner().q().begin(), l.planner().q().end());
  };
  VectorPolicyField dvpf(lattice_, basis_, copy_q(dvpf_learner), speed, PolicyKind::kDvpf);
  VectorPolicyField vanilla(lattice_, basis_, copy_q(vanilla_learner), speed, PolicyKind::kVanilla);
  KinematicPlant plant;
  RolloutOptions ro;
  ro.seeds = 3;
  Table2 table;
  table.dvpf = evaluate_policy(lattice_, dvpf, plant, demos, ro);
  table.vanilla = evaluate_policy(lattice_, vanilla, plant, demos, ro);
  std::printf("%s", format_table2(table, "synthetic circle").c_str());
  EXPECT_EQ(table.dvpf.rollouts, 3u);
  // The symmetric metric also requires covering the demonstrated path.
  ro.deviation = DeviationMetric::kSymmetric;
  const double dvpf_sym = evaluate_policy(lattice_, dvpf, plant, demos, ro).deviation;
  const double vanilla_sym = evaluate_policy(lattice_, vanilla, plant, demos, ro).deviation;
  std::printf("symmetric deviation: dvpf %.4f vanilla %.4f\n", dvpf_sym, vanilla_sym);
  EXPECT_LT(dvpf_sym, 0.03);
  EXPECT_LT(dvpf_sym, vanilla_sym);
  EXPECT_LT(table.dvpf.deviation, 0.03);
  EXPECT_LT(table.dvpf.deviation, table.vanilla.deviation);
  EXPECT_LT(table.dvpf.max_accel, table.vanilla.max_accel);
}

// Tests that weight decay bounds the learned reward.
TEST_F(RewardLearnerTest, RewardDecayShrinksRewards) {
  const std::vector<Demonstration> demos{circle_demo(1.0)};
  double max_abs[2] = {0.0, 0.0};
  for (int run = 0; run < 2; ++run) {
    RewardTrainOptions options;
    options.epochs = 4;
    options.chunk_steps = 32;
    options.reward_decay = run == 0 ? 0.0 : 2.0;
    RewardLearner learner(lattice_, model_, basis_, options);
    learner.add_demonstrations(demos);
    learner.train();
    for (float r : learner.planner().reward())
      max_abs[run] = std::max(max_abs[run], static_cast<double>(std::abs(r)));
  }
  EXPECT_LT(max_abs[1], max_abs[0]);
}

// Tests the zero-mean reward invariant: with Adam (per-entry moments, so per-step updates do not
// sum to zero over the actions) sum_a R(s, a) drifts away from zero; with zero_mean_reward it
// stays zero in every state, and plain SGD keeps it zero by itself (sum_a dL/dR(s, a) = 0).
TEST_F(RewardLearnerTest, ZeroMeanRewardKeepsPerStateSumZero) {
  const std::vector<Demonstration> demos{circle_demo(1.0)};
  const auto max_state_sum = [&](RewardTrainOptions::Optimizer opt, bool zero_mean) {
    RewardTrainOptions options;
    options.optimizer = opt;
    options.zero_mean_reward = zero_mean;
    options.epochs = 3;
    options.chunk_steps = 32;
    options.final_sweeps = 0;
    RewardLearner learner(lattice_, model_, basis_, options);
    learner.add_demonstrations(demos);
    learner.train();
    const std::size_t n = lattice_.size();
    double worst = 0.0, max_abs = 0.0;
    for (std::size_t s = 0; s < n; ++s) {
      double sum = 0.0;
      for (int a = 0; a < kNumActions; ++a) {
        const double r = learner.planner().reward()[static_cast<std::size_t>(a) * n + s];
        sum += r;
        max_abs = std::max(max_abs, std::abs(r));
      }
      worst = std::max(worst, std::abs(sum));
    }
    EXPECT_GT(max_abs, 0.01);  // something was learned
    return worst;
  };
  using O = RewardTrainOptions::Optimizer;
  EXPECT_GT(max_state_sum(O::kAdam, false), 0.05);
  EXPECT_LT(max_state_sum(O::kAdam, true), 1e-4);
  EXPECT_LT(max_state_sum(O::kRmsProp, true), 1e-4);
  EXPECT_LT(max_state_sum(O::kSgd, false), 1e-4);
}

// Tests that min_altitude_m leaves out the steps below it.
TEST_F(RewardLearnerTest, MinAltitudeSkipsLowSteps) {
  Demonstration d = circle_demo(0.25);
  for (std::size_t t = 0; t < 5; ++t) d.state[t].z() = 0.3;
  RewardTrainOptions options;
  options.steps.min_altitude_m = 0.5;
  RewardLearner learner(lattice_, model_, basis_, options);
  learner.add_demonstrations(std::vector<Demonstration>{d});
  EXPECT_EQ(learner.num_samples(), d.steps() - 5);
  RewardTrainOptions bad;
  bad.steps.min_altitude_m = std::nan("");
  EXPECT_THROW(RewardLearner(lattice_, model_, basis_, bad), std::invalid_argument);
  bad = {};
  bad.steps.cruise_band_m = -0.1;
  EXPECT_THROW(RewardLearner(lattice_, model_, basis_, bad), std::invalid_argument);
}

// Tests that cruise_band_m keeps only the steps near each demonstration's own highest z.
TEST_F(RewardLearnerTest, CruiseBandIsPerDemonstration) {
  Demonstration low = circle_demo(0.25), high = circle_demo(0.25);
  for (std::size_t t = 0; t < low.state.size(); ++t) low.state[t].z() = 0.4;
  for (std::size_t t = 0; t < 5; ++t) high.state[t].z() = 0.55;  // climb: 0.2 below the top
  RewardTrainOptions options;
  options.steps.cruise_band_m = 0.1;
  RewardLearner learner(lattice_, model_, basis_, options);
  learner.add_demonstrations(std::vector<Demonstration>{low, high});
  EXPECT_EQ(learner.num_samples(), low.steps() + high.steps() - 5);
}

// Tests that the vanilla target is the one-hot of the dominant action and hover steps are skipped.
TEST_F(RewardLearnerTest, OneHotTargetsAndHoverSkipping) {
  Demonstration d = circle_demo(0.25);
  d.action[3] = Velocity4::Zero();
  RewardTrainOptions options;
  options.target = RewardTrainOptions::Target::kOneHot;
  options.chunk_steps = 10;
  RewardLearner learner(lattice_, model_, basis_, options);
  learner.add_demonstrations(std::vector<Demonstration>{d});
  EXPECT_EQ(learner.num_samples(), d.steps() - 1);
  EXPECT_EQ(learner.num_chunks(), (learner.num_samples() + 9) / 10);
  for (const auto& c : learner.chunks()) {
    for (const auto& s : c) {
      double sum = 0.0, mx = 0.0;
      for (double v : s.target) {
        sum += v;
        mx = std::max(mx, v);
      }
      EXPECT_DOUBLE_EQ(sum, 1.0);
      EXPECT_DOUBLE_EQ(mx, 1.0);
    }
  }
}

// Tests that filter beliefs are normalised, and bad options are rejected.
TEST_F(RewardLearnerTest, FilterBeliefsAndBadOptions) {
  RewardTrainOptions options;
  options.belief = RewardTrainOptions::BeliefSource::kFilter;
  options.filter.observation = ObservationModel::from_lattice(lattice_);
  RewardLearner learner(lattice_, model_, basis_, options);
  learner.add_demonstrations(std::vector<Demonstration>{circle_demo(0.2)});
  ASSERT_GT(learner.num_samples(), 0u);
  for (const auto& c : learner.chunks()) {
    for (const auto& s : c) EXPECT_NEAR(s.belief.mass(), 1.0, 1e-9);
  }
  const auto make = [&](RewardTrainOptions o) { RewardLearner l(lattice_, model_, basis_, o); };
  RewardTrainOptions bad;
  bad.temperature = 0.0;
  EXPECT_THROW(make(bad), std::invalid_argument);
  bad = {};
  bad.learning_rate = -1.0;
  EXPECT_THROW(make(bad), std::invalid_argument);
  bad = {};
  bad.chunk_steps = 0;
  EXPECT_THROW(make(bad), std::invalid_argument);
  bad = {};
  bad.reward_decay = -0.1;
  EXPECT_THROW(make(bad), std::invalid_argument);
  bad = {};
  bad.vi.gamma = 1.5;
  EXPECT_THROW(make(bad), std::invalid_argument);
}

// A demonstration through the given states, actions the executed velocities.
Demonstration through(const std::vector<State4>& states) {
  Demonstration d;
  d.name = "through";
  d.dt_s = 0.1;
  d.state = states;
  for (std::size_t t = 0; t + 1 < states.size(); ++t) d.action.push_back(d.executed_velocity(t));
  return d;
}

// Tests the vanilla QMDP-RCNN's discretised demonstration: dwell steps add no move, a diagonal
// step becomes two one-cell moves in the order it crosses the boundaries (through the
// intermediate cell), a hover's back-and-forth jitter is erased as a short loop, and a loop
// wider than loop_max_m (a lap) is kept.
TEST(DiscretiseTest, MovesOfTheNearestCellPath) {
  const Lattice lattice(testing::test_spec(10, 10, 5, 8));  // 0.1 m cells
  const double yaw = lattice.point(std::size_t{0})[3];
  const auto at = [&](double x, double y, double z) { return State4(x, y, z, yaw); };
  const auto cell = [&](int x, int y, int z) { return lattice.index({x, y, z, 0}); };
  {
    // Two dwell steps in (1,1,1), then a diagonal step from (0.11, 0.11) to (0.23, 0.19): it
    // crosses x = 0.15 a third of the way, y = 0.15 halfway, so +x first, then +y.
    const Demonstration d =
        through({at(0.1, 0.1, 0.1), at(0.11, 0.1, 0.1), at(0.11, 0.11, 0.1), at(0.23, 0.19, 0.1)});
    const std::vector<CellMove> m = discretise(lattice, d, 0.5);
    ASSERT_EQ(m.size(), 2u);
    EXPECT_EQ(m[0].cell, cell(1, 1, 1));
    EXPECT_EQ(m[0].action, static_cast<int>(Action::kPosX));
    EXPECT_EQ(m[0].step, 2u);
    EXPECT_EQ(m[1].cell, cell(2, 1, 1));  // the intermediate cell
    EXPECT_EQ(m[1].action, static_cast<int>(Action::kPosY));
  }
  {
    // A climb, a hover jittering between z cells 3 and 2 and across x, then a move along +y:
    // the jitter is erased, so (1,1,3) keeps only the move by which the path finally leaves it.
    const Demonstration d =
        through({at(0.1, 0.1, 0.1), at(0.1, 0.1, 0.2), at(0.1, 0.1, 0.3), at(0.1, 0.1, 0.2),
                 at(0.1, 0.1, 0.3), at(0.2, 0.1, 0.3), at(0.1, 0.1, 0.3), at(0.1, 0.2, 0.3)});
    const std::vector<CellMove> m = discretise(lattice, d, 0.5);
    ASSERT_EQ(m.size(), 3u);
    EXPECT_EQ(m[0].action, static_cast<int>(Action::kPosZ));
    EXPECT_EQ(m[1].action, static_cast<int>(Action::kPosZ));
    EXPECT_EQ(m[2].cell, cell(1, 1, 3));
    EXPECT_EQ(m[2].action, static_cast<int>(Action::kPosY));
    // Without erasure every move is kept, the hover's back-and-forth included.
    EXPECT_EQ(discretise(lattice, d, -1.0).size(), 7u);
  }
  {
    // A square lap of 0.4 m sides back to its start, then on: kept with loop_max_m 0.3, erased
    // with 0.5.
    std::vector<State4> s;
    for (int i = 0; i <= 4; ++i) s.push_back(at(0.1 + 0.1 * i, 0.1, 0.1));
    for (int i = 1; i <= 4; ++i) s.push_back(at(0.5, 0.1 + 0.1 * i, 0.1));
    for (int i = 1; i <= 4; ++i) s.push_back(at(0.5 - 0.1 * i, 0.5, 0.1));
    for (int i = 1; i <= 4; ++i) s.push_back(at(0.1, 0.5 - 0.1 * i, 0.1));
    s.push_back(at(0.2, 0.1, 0.1));
    const Demonstration d = through(s);
    EXPECT_EQ(discretise(lattice, d, 0.3).size(), 17u);
    EXPECT_EQ(discretise(lattice, d, 0.5).size(), 1u);
  }
}

// Tests that kCellMove trains one one-hot sample per move, on its cell, and needs nearest-cell
// beliefs.
TEST_F(RewardLearnerTest, CellMoveTargetsAreTheDiscretisedMoves) {
  const Demonstration d = circle_demo(0.5);
  RewardTrainOptions options;
  options.target = RewardTrainOptions::Target::kCellMove;
  EXPECT_THROW(RewardLearner(lattice_, model_, basis_, options), std::invalid_argument);
  options.belief = RewardTrainOptions::BeliefSource::kNearestCell;
  RewardLearner learner(lattice_, model_, basis_, options);
  learner.add_demonstrations(std::vector<Demonstration>{d});
  const std::vector<CellMove> moves = discretise(lattice_, d, options.cell_move_loop_max_m);
  ASSERT_GT(moves.size(), 4u);
  ASSERT_EQ(learner.num_samples(), moves.size());
  std::size_t k = 0;
  for (const auto& c : learner.chunks()) {
    for (const RewardSample& s : c) {
      ASSERT_EQ(s.belief.size(), 1u);
      EXPECT_EQ(s.belief.index[0], moves[k].cell);
      EXPECT_EQ(s.target, one_hot(moves[k].action));
      ++k;
    }
  }
}

}  // namespace
}  // namespace dvpf::core
