#include "dvpf/core/transition_metrics.hpp"

#include <cmath>
#include <functional>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace dvpf::core {
namespace {

using testing::test_spec;

constexpr double kDt = 0.1;  // with 0.1 m cells: 1 m/s is one cell per step

// A flight of piecewise-constant axis-aligned commands (10 steps each, speed 0.5 m/s or
// 0.5 rad/s) that turns back before the lattice edges; the vehicle executes response(command)
// exactly. Deterministic for a seed.
Demonstration flight(const Lattice& l, std::uint64_t seed, int steps,
                     const std::function<Velocity4(const Velocity4&)>& response) {
  std::mt19937_64 rng(seed);
  Demonstration d;
  d.name = "flight" + std::to_string(seed);
  d.dt_s = kDt;
  State4 s(0.45, 0.45, 0.25, 0.0);
  d.state.push_back(s);
  Velocity4 cmd = Velocity4::Zero();
  for (int t = 0; t < steps; ++t) {
    if (t % 10 == 0) {
      cmd.setZero();
      const int j = static_cast<int>(rng() % kNumActions);
      cmd[action_axis(j)] = 0.5 * action_sign(j);
    }
    for (int a = 0; a < 3; ++a) {  // turn back before an edge
      const double next = s[a] + 2.0 * cmd[a] * kDt;
      if (next < l.spec().x.min_m + 0.15 || next > (a == 2 ? l.spec().z.max_m : 0.85)) {
        cmd[a] = -cmd[a];
      }
    }
    d.action.push_back(cmd);
    s += response(cmd) * kDt;
    d.state.push_back(s);
  }
  return d;
}

Velocity4 identity_response(const Velocity4& a) { return a; }
// A learnable disturbance: x gain 0.5, -y half again as fast, z unaffected.
Velocity4 disturbed_response(const Velocity4& a) {
  Velocity4 v = a;
  v[0] *= 0.5;
  if (v[1] < 0.0) v[1] *= 1.5;
  return v;
}

class TransitionMetricsTest : public ::testing::Test {
 protected:
  TransitionMetricsTest()
      : lattice_(test_spec(10, 10, 5, 8)),
        basis_(ActionScale::from_lattice(lattice_, kDt)),
        options_(metric_options(lattice_)) {}

  static TransitionMetricsOptions metric_options(const Lattice& l) {
    TransitionMetricsOptions o;
    o.observation = ObservationModel::from_lattice(l);
    return o;
  }

  TransitionModel train(std::span<const Demonstration> demos) const {
    const SampleSet set = make_transition_samples(lattice_, basis_, demos);
    TransitionTrainOptions o;
    o.epochs = 60;
    return train_transition_model(lattice_, set.samples, o);
  }

  Lattice lattice_;
  ActionBasis basis_;
  TransitionMetricsOptions options_;
};

// Tests that the fractional shift kernel is a distribution whose mean is the (clamped) offset.
TEST(FractionalShiftKernel, IsADistributionWithTheOffsetAsMean) {
  const std::vector<Eigen::Vector4d> offsets = {
      Eigen::Vector4d::Zero(), Eigen::Vector4d(0.3, 0.0, 0.0, 0.0),
      Eigen::Vector4d(-0.7, 0.2, 0.5, -0.1), Eigen::Vector4d(1.0, -1.0, 1.0, -1.0),
      Eigen::Vector4d(2.5, -3.0, 0.0, 0.4)};
  for (const Eigen::Vector4d& o : offsets) {
    const Kernel k = fractional_shift_kernel(o);
    double sum = 0.0;
    for (double v : k) {
      EXPECT_GE(v, 0.0);
      sum += v;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    const Eigen::Vector4d clamped = o.cwiseMax(-1.0).cwiseMin(1.0);
    EXPECT_LT((expected_offset_cells(k) - clamped).norm(), 1e-12) << o.transpose();
  }
  EXPECT_NEAR(fractional_shift_kernel(Eigen::Vector4d::Zero())[kCentreTap], 1.0, 1e-15);
  EXPECT_THROW(fractional_shift_kernel(Eigen::Vector4d(std::nan(""), 0, 0, 0)),
               std::invalid_argument);
}

// Tests that the linear fit recovers an affine response exactly and keeps the nominal
// response on an axis that was never commanded.
TEST_F(TransitionMetricsTest, LinearMapRecoversAnAffineResponse) {
  // Commands on x and y only (z and yaw never commanded): v = G a + b on x, y.
  const auto response = [](const Velocity4& a) {
    return Velocity4(0.8 * a[0] + 0.1 * a[1] + 0.05, 1.2 * a[1] - 0.02, 0.0, 0.0);
  };
  std::vector<Demonstration> demos;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Demonstration d;
  d.dt_s = kDt;
  d.state.push_back(State4(0.45, 0.45, 0.2, 0.0));
  for (int t = 0; t < 300; ++t) {
    const Velocity4 a(u(rng), u(rng), 0.0, 0.0);
    d.action.push_back(a);
    d.state.push_back(d.state.back() + response(a) * kDt);
  }
  demos.push_back(d);
  const LinearVelocityMap map = LinearVelocityMap::fit(demos, options_.steps, 1e-9);
  for (int k = 0; k < 20; ++k) {
    const Velocity4 a(u(rng), u(rng), u(rng), u(rng));
    Velocity4 expected = response(a);
    expected[2] = a[2];  // never commanded: the nominal response
    expected[3] = a[3];
    EXPECT_LT((map.predict(a) - expected).norm(), 1e-4) << a.transpose();
  }
  EXPECT_EQ(LinearVelocityMap::fit({}, options_.steps).matrix(), LinearVelocityMap().matrix());
  EXPECT_THROW(LinearVelocityMap::fit(demos, options_.steps, 0.0), std::invalid_argument);
}

// Tests that the learned model's Table 1 from the metrics is exactly evaluate_table1's.
TEST_F(TransitionMetricsTest, LearnedTable1MatchesEvaluateTable1) {
  const std::vector<Demonstration> demos = {flight(lattice_, 1, 200, disturbed_response)};
  const TransitionModel m = TransitionModel::random(5, 0.8);
  const TransitionScore s =
      score_transition_model(lattice_, basis_, TransitionPredictor::learned(m), demos, options_);
  const Table1 t = evaluate_table1(lattice_, basis_, m, demos);
  EXPECT_EQ(s.table1.samples, t.samples);
  EXPECT_DOUBLE_EQ(s.table1.all, t.all);
  for (std::size_t j = 0; j < kNumActions; ++j) {
    EXPECT_EQ(s.table1.count[j], t.count[j]);
    if (t.count[j] > 0) {
      EXPECT_DOUBLE_EQ(s.table1.cosine[j], t.cosine[j]);
    }
  }
}

// Tests that without disturbance the nominal model is exact (RMSE 0, tracking within the
// observation noise) and that its log-likelihood is bounded by 0 and log(floor).
TEST_F(TransitionMetricsTest, NominalIsExactWithoutDisturbance) {
  const std::vector<Demonstration> demos = {flight(lattice_, 2, 300, identity_response)};
  const TransitionScore s =
      score_transition_model(lattice_, basis_, TransitionPredictor::nominal(), demos, options_);
  EXPECT_EQ(s.samples, 300u);
  EXPECT_EQ(s.tracking_steps, 75u);
  EXPECT_LT(s.velocity_rmse_mps, 1e-9);
  EXPECT_LT(s.velocity_rmse_relative, 1e-9);
  EXPECT_NEAR(s.table1.all, 1.0, 1e-9);
  EXPECT_LE(s.log_likelihood, 0.0);
  EXPECT_GE(s.log_likelihood, std::log(options_.likelihood_floor));
  EXPECT_LT(s.tracking_error_m, 0.05);
}

// Tests that under a learnable disturbance the learned model beats the nominal one in RMSE
// and tracking on a flight it was not trained on, that the linear fit captures it too, and
// that a model learned on swapped actions fails. (Its log-likelihood is not asserted: the
// kernels trained by the belief loss are broader than the nominal shift, see the issue 10
// note.)
TEST_F(TransitionMetricsTest, LearnedBeatsNominalUnderALearnableDisturbance) {
  const std::vector<Demonstration> train_set = {flight(lattice_, 3, 600, disturbed_response)};
  const std::vector<Demonstration> held_out = {flight(lattice_, 4, 300, disturbed_response)};
  const TransitionModel m = train(train_set);
  const TransitionComparison c = compare_transition_models(
      lattice_, basis_, m, false, LinearVelocityMap::fit(train_set, options_.steps), held_out,
      options_);
  EXPECT_GT(c.nominal.velocity_rmse_mps, 0.1);
  EXPECT_LT(c.learned.velocity_rmse_mps, 0.5 * c.nominal.velocity_rmse_mps);
  EXPECT_LT(c.learned.tracking_error_m, c.nominal.tracking_error_m);
  EXPECT_LT(c.linear.velocity_rmse_mps, 0.5 * c.nominal.velocity_rmse_mps);
  // Swapped actions (+x <-> -x learned on the mirrored flight) must fail the same evaluation.
  std::vector<Demonstration> swapped = train_set;
  for (Velocity4& a : swapped[0].action) a[0] = -a[0];
  const TransitionModel bad = train(swapped);
  const TransitionScore b = score_transition_model(
      lattice_, basis_, TransitionPredictor::learned(bad), held_out, options_);
  EXPECT_GT(b.velocity_rmse_mps, c.nominal.velocity_rmse_mps);
  EXPECT_LT(b.log_likelihood, c.learned.log_likelihood);
}

// Tests that moving steps exclude near-zero commands and that bad options name the field.
TEST_F(TransitionMetricsTest, MovingStepsAndOptionErrors) {
  Demonstration d = flight(lattice_, 5, 100, identity_response);
  for (int t = 0; t < 100; t += 2) d.action[static_cast<std::size_t>(t)] *= 0.2;  // 0.1 m/s
  const TransitionScore s =
      score_transition_model(lattice_, basis_, TransitionPredictor::nominal(), {&d, 1}, options_);
  EXPECT_LT(s.table1_moving.samples, s.table1.samples);
  const auto message = [&](TransitionMetricsOptions o) {
    try {
      score_transition_model(lattice_, basis_, TransitionPredictor::nominal(), {&d, 1}, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  TransitionMetricsOptions o = options_;
  o.drop_every = 1;
  EXPECT_TRUE(std::regex_search(message(o), std::regex("drop_every.*>= 2"))) << message(o);
  o = options_;
  o.likelihood_floor = 0.0;
  EXPECT_TRUE(std::regex_search(message(o), std::regex("likelihood_floor"))) << message(o);
}

// Tests the steady steps: on a flight whose vehicle follows each command change through a
// first-order lag (0.2 s), the nominal model's RMSE over every step carries the transient
// while over the steady steps (command unchanged for steady_s = 1 s, i.e. > 5 time constants)
// it is near zero; the steady count is what the command history gives.
TEST_F(TransitionMetricsTest, SteadyStepsExcludeTheResponseTransient) {
  Demonstration d;
  d.name = "lagged";
  d.dt_s = kDt;
  State4 s(0.2, 0.45, 0.25, 0.0);
  d.state.push_back(s);
  Velocity4 v = Velocity4::Zero();
  constexpr int kSegment = 30;  // 3 s per command, +x and -x in turn at 0.2 m/s
  constexpr double kTau = 0.2;
  for (int t = 0; t < 4 * kSegment; ++t) {
    Velocity4 cmd = Velocity4::Zero();
    cmd[0] = (t / kSegment) % 2 == 0 ? 0.2 : -0.2;
    d.action.push_back(cmd);
    v += (cmd - v) * (1.0 - std::exp(-kDt / kTau));
    s += v * kDt;
    d.state.push_back(s);
  }
  const TransitionScore n =
      score_transition_model(lattice_, basis_, TransitionPredictor::nominal(), {&d, 1}, options_);
  // Steady: the last 20 of each segment's 30 steps (10 steps of 0.1 s with the same command
  // before them).
  EXPECT_EQ(n.steady_samples, 4u * 20u);
  EXPECT_EQ(n.samples, 4u * kSegment);
  EXPECT_GT(n.velocity_rmse_mps, 0.05);
  EXPECT_LT(n.velocity_rmse_steady_mps, 0.01);
  EXPECT_GT(n.log_likelihood_steady, n.log_likelihood);
  TransitionMetricsOptions o = options_;
  o.steps.steady_s = -1.0;
  EXPECT_THROW(score_transition_model(lattice_, basis_, TransitionPredictor::nominal(), {&d, 1}, o),
               std::invalid_argument);
}

}  // namespace
}  // namespace dvpf::core
