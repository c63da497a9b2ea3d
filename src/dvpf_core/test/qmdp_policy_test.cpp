#include "dvpf/core/qmdp_policy.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace dvpf::core {
namespace {

constexpr double kTol = 1e-12;

class QmdpPolicyTest : public ::testing::Test {
 protected:
  Lattice lattice_{testing::test_spec(6, 5, 3, 4)};
  ActionBasis basis_{ActionScale::from_lattice(lattice_, 0.1)};

  // Q(s, a) = +1 for action `good` everywhere, 0 otherwise.
  std::vector<float> constant_q(int good) const {
    std::vector<float> q(kNumActions * lattice_.size(), 0.0f);
    for (std::size_t s = 0; s < lattice_.size(); ++s)
      q[static_cast<std::size_t>(good) * lattice_.size() + s] = 1.0f;
    return q;
  }
  SpeedModel uniform_speed(double scaled) const {
    return SpeedModel::from_parts(lattice_, std::vector<double>(lattice_.size(), 0.0),
                                  std::vector<double>(lattice_.size(), 0.0), scaled, 1.0);
  }
};

// Tests that Q(b, a) is the belief-weighted sum of Q(s, a).
TEST_F(QmdpPolicyTest, BeliefQIsBeliefWeightedSum) {
  std::vector<float> q(kNumActions * lattice_.size());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = static_cast<float>(i % 97) * 0.01f;
  SparseBelief b;
  b.index = {3, 40, 77};
  b.prob = {0.2, 0.5, 0.3};
  const ActionValues qb = belief_q(q, lattice_.size(), b);
  for (int a = 0; a < kNumActions; ++a) {
    double expected = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i)
      expected += b.prob[i] * static_cast<double>(
                                  q[static_cast<std::size_t>(a) * lattice_.size() + b.index[i]]);
    EXPECT_NEAR(qb[static_cast<std::size_t>(a)], expected, kTol);
  }
  SparseBelief out_of_range;
  out_of_range.index = {static_cast<std::uint32_t>(lattice_.size())};
  out_of_range.prob = {1.0};
  EXPECT_THROW(belief_q(q, lattice_.size(), out_of_range), std::invalid_argument);
  EXPECT_THROW(belief_q(q, lattice_.size() + 1, b), std::invalid_argument);
}

// Tests softmax normalisation, temperature, overflow safety and bad temperatures.
TEST_F(QmdpPolicyTest, SoftmaxIsStableAndValidatesTemperature) {
  const ActionValues q{1000.0, 999.0, 0, 0, 0, 0, 0, -1e300};
  const Beta y = softmax(q, 1.0);
  double sum = 0.0;
  for (double v : y) {
    EXPECT_TRUE(std::isfinite(v));
    sum += v;
  }
  EXPECT_NEAR(sum, 1.0, kTol);
  EXPECT_NEAR(y[0] / y[1], std::exp(1.0), 1e-9);
  const Beta hot = softmax(ActionValues{1, 0, 0, 0, 0, 0, 0, 0}, 0.01);
  EXPECT_GT(hot[0], 0.999);
  for (double t : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    EXPECT_THROW(softmax(q, t), std::invalid_argument) << t;
  }
}

// Tests that the DVPF command follows the field direction at the speed model's speed.
TEST_F(QmdpPolicyTest, DvpfCommandHasFieldDirectionAndModelSpeed) {
  std::vector<float> q(kNumActions * lattice_.size(), 0.0f);
  // +x and +y equally good, everything else much worse: direction (1, 1, 0, 0) / 2.
  for (std::size_t s = 0; s < lattice_.size(); ++s) {
    for (int a = 0; a < kNumActions; ++a)
      q[static_cast<std::size_t>(a) * lattice_.size() + s] = -30.0f;
    q[0 * lattice_.size() + s] = 0.0f;
    q[2 * lattice_.size() + s] = 0.0f;
  }
  VectorPolicyField field(lattice_, basis_, q, uniform_speed(0.5), PolicyKind::kDvpf);
  const State4 s(0.21, 0.13, 0.1, 0.4);
  const Eigen::Vector4d pi = field.field(s);
  EXPECT_NEAR(pi[0], 0.5, 1e-9);
  EXPECT_NEAR(pi[1], 0.5, 1e-9);
  const Velocity4 v = field.command(s);
  EXPECT_NEAR(basis_.scaled_l1(v), 0.5, 1e-9);
  EXPECT_NEAR(v[0] / basis_.scale().vx_mps, 0.25, 1e-9);
  EXPECT_NEAR(v[1] / basis_.scale().vy_mps, 0.25, 1e-9);
  // The same from a belief.
  const Velocity4 vb = field.command(SparseBelief::from_memberships(lattice_.memberships(s)));
  EXPECT_NEAR((vb - v).norm(), 0.0, 1e-9);
}

// Tests that without normalisation the command shrinks with the field's L1 norm.
TEST_F(QmdpPolicyTest, UnnormalisedDirectionScalesWithFieldNorm) {
  std::vector<float> q(kNumActions * lattice_.size(), 0.0f);
  // +x preferred over -x by log 3: y(+x) = 3 y(-x); the rest far below.
  for (std::size_t s = 0; s < lattice_.size(); ++s) {
    for (int a = 2; a < kNumActions; ++a)
      q[static_cast<std::size_t>(a) * lattice_.size() + s] = -40.0f;
    q[s] = static_cast<float>(std::log(3.0));
  }
  PolicyOptions o;
  o.normalise_direction = false;
  VectorPolicyField field(lattice_, basis_, q, uniform_speed(0.8), PolicyKind::kDvpf, o);
  const Velocity4 v = field.command(State4(0.2, 0.2, 0.1, 0.0));
  EXPECT_NEAR(v[0] / basis_.scale().vx_mps, 0.8 * 0.5, 1e-6);  // |d|_1 = 0.75 - 0.25
  VectorPolicyField normalised(lattice_, basis_, q, uniform_speed(0.8), PolicyKind::kDvpf);
  EXPECT_NEAR(normalised.command(State4(0.2, 0.2, 0.1, 0.0))[0] / basis_.scale().vx_mps, 0.8, 1e-6);
}

// Tests that a field with no preferred direction commands zero velocity.
TEST_F(QmdpPolicyTest, UniformFieldCommandsZero) {
  std::vector<float> q(kNumActions * lattice_.size(), 0.0f);
  VectorPolicyField field(lattice_, basis_, q, uniform_speed(0.5), PolicyKind::kDvpf);
  EXPECT_EQ(field.command(State4(0.2, 0.2, 0.1, 0.0)), Velocity4::Zero());
}

// Tests the vanilla command: argmax action at the nominal (or mean demonstrated) speed.
TEST_F(QmdpPolicyTest, VanillaCommandIsUnitBasisVelocity) {
  VectorPolicyField nominal(lattice_, basis_, constant_q(3), uniform_speed(0.4),
                            PolicyKind::kVanilla);
  const Velocity4 v = nominal.command(State4(0.2, 0.2, 0.1, 0.0));
  EXPECT_NEAR(v[1], -basis_.scale().vy_mps, 1e-12);
  EXPECT_NEAR(v[0] * v[0] + v[2] * v[2] + v[3] * v[3], 0.0, 1e-24);
  PolicyOptions o;
  o.vanilla_scaled_speed = 0.0;
  VectorPolicyField mean(lattice_, basis_, constant_q(3), uniform_speed(0.4), PolicyKind::kVanilla,
                         o);
  EXPECT_NEAR(mean.command(State4(0.2, 0.2, 0.1, 0.0))[1], -0.4 * basis_.scale().vy_mps, 1e-12);
}

// Tests the speed model: local mean on visited cells, global mean far away, hover skipped.
TEST_F(QmdpPolicyTest, SpeedModelShrinksToGlobalMean) {
  Lattice big(testing::test_spec(20, 3, 3, 4));
  ActionBasis basis(ActionScale::from_lattice(big, 0.1));
  Demonstration d;
  d.dt_s = 0.1;
  // Slow (0.2 cells/step) near x = 0.2, fast (0.8) near x = 1.5, one hover step.
  for (int i = 0; i < 200; ++i) d.state.emplace_back(i < 100 ? 0.2 : 1.5, 0.1, 0.1, 0.0);
  for (int i = 0; i < 199; ++i) {
    const double cells = i < 100 ? 0.2 : 0.8;
    d.action.emplace_back(cells * basis.scale().vx_mps, 0.0, 0.0, 0.0);
  }
  d.action[150] = Velocity4::Zero();
  const std::vector<Demonstration> demos{d};
  const SpeedModel m =
      SpeedModel::fit(big, basis, demos, 1.0, StepSelection{.min_scaled_l1 = 0.01});
  EXPECT_NEAR(m.global_mean(), (100 * 0.2 + 98 * 0.8) / 198.0, 1e-9);
  EXPECT_NEAR(m.scaled_speed(State4(0.2, 0.1, 0.1, 0.0)), 0.2, 0.01);
  EXPECT_NEAR(m.scaled_speed(State4(1.5, 0.1, 0.1, 0.0)), 0.8, 0.01);
  EXPECT_NEAR(m.scaled_speed(State4(1.0, 0.1, 0.1, 0.0)), m.global_mean(), 1e-9);
  EXPECT_THROW(SpeedModel::from_parts(big, {1.0}, {1.0}, 0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(SpeedModel(big, 0.0), std::invalid_argument);
}

// Tests that the nearest-cell belief is the corner with the largest membership.
TEST_F(QmdpPolicyTest, NearestCellBeliefPicksLargestMembership) {
  const State4 s(0.32, 0.18, 0.04, 0.1);
  const SparseBelief b = nearest_cell_belief(lattice_, s);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b.prob[0], 1.0);
  const Coord4 c = lattice_.coord(b.index[0]);
  EXPECT_EQ(c[0], 3);
  EXPECT_EQ(c[1], 2);
  EXPECT_EQ(c[2], 0);
  EXPECT_EQ(c[3], 2);  // yaw points at -pi + k pi / 2: 0.1 rad is nearest to k = 2
}

// Tests that the field rejects mismatched inputs.
TEST_F(QmdpPolicyTest, FieldRejectsBadInputs) {
  std::vector<float> q = constant_q(0);
  q.pop_back();
  EXPECT_THROW(VectorPolicyField(lattice_, basis_, q, uniform_speed(0.1), PolicyKind::kDvpf),
               std::invalid_argument);
  q = constant_q(0);
  q[5] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(VectorPolicyField(lattice_, basis_, q, uniform_speed(0.1), PolicyKind::kDvpf),
               std::invalid_argument);
  const Lattice other(testing::test_spec(7, 5, 3, 4));
  const SpeedModel wrong = SpeedModel::from_parts(other, std::vector<double>(other.size(), 0.0),
                                                  std::vector<double>(other.size(), 0.0), 0.1, 1.0);
  EXPECT_THROW(VectorPolicyField(lattice_, basis_, constant_q(0), wrong, PolicyKind::kDvpf),
               std::invalid_argument);
  PolicyOptions o;
  o.temperature = 0.0;
  EXPECT_THROW(
      VectorPolicyField(lattice_, basis_, constant_q(0), uniform_speed(0.1), PolicyKind::kDvpf, o),
      std::invalid_argument);
  PolicyOptions bad_limits;
  bad_limits.limits.max_yaw_rate_radps = -1.0;
  try {
    VectorPolicyField(lattice_, basis_, constant_q(0), uniform_speed(0.1), PolicyKind::kDvpf,
                      bad_limits);
    ADD_FAILURE() << "a negative yaw-rate limit was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_yaw_rate_radps"), std::string::npos) << e.what();
  }
}

// Tests that a field with vehicle limits never commands beyond them, anywhere (a random field
// at random states, both kinds), keeps the direction of the translation and clamps the yaw
// rate on its own; the same field without limits does exceed them (so the bound is the
// limits' doing, not the speed model's).
TEST_F(QmdpPolicyTest, LimitsBoundEveryCommandAndKeepTheDirection) {
  std::mt19937 rng(7);
  std::normal_distribution<float> n(0.0f, 2.0f);
  std::vector<float> q(kNumActions * lattice_.size());
  for (float& v : q) v = n(rng);
  const double scaled_speed = 3.0;  // well above the limits below
  const Velocity4 nominal = basis_.velocity(one_hot(0), scaled_speed);
  PolicyOptions limited;
  limited.limits.max_speed_xy_mps = 0.4 * nominal[0];
  limited.limits.max_speed_z_mps = 0.3 * nominal[0];
  limited.limits.max_yaw_rate_radps = 0.2 * basis_.velocity(one_hot(6), scaled_speed)[3];
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const LatticeSpec& spec = lattice_.spec();
  for (PolicyKind kind : {PolicyKind::kDvpf, PolicyKind::kVanilla}) {
    PolicyOptions free_options;
    free_options.vanilla_scaled_speed = scaled_speed;
    limited.vanilla_scaled_speed = scaled_speed;
    VectorPolicyField free(lattice_, basis_, q, uniform_speed(scaled_speed), kind, free_options);
    VectorPolicyField bounded(lattice_, basis_, q, uniform_speed(scaled_speed), kind, limited);
    int free_over = 0;
    for (int i = 0; i < 2000; ++i) {
      const State4 s(spec.x.min_m + u(rng) * (spec.x.max_m - spec.x.min_m),
                     spec.y.min_m + u(rng) * (spec.y.max_m - spec.y.min_m),
                     spec.z.min_m + u(rng) * (spec.z.max_m - spec.z.min_m),
                     -kPi + u(rng) * 2.0 * kPi);
      const Velocity4 f = free.command(s);
      const Velocity4 b = bounded.command(s);
      if (exceeds_limits(f, limited.limits)) ++free_over;
      ASSERT_FALSE(exceeds_limits(b, limited.limits)) << "state " << i << ": " << b.transpose();
      // Direction kept: b's translation is a non-negative multiple of f's.
      const Eigen::Vector3d ft = f.head<3>(), bt = b.head<3>();
      EXPECT_NEAR(ft.cross(bt).norm(), 0.0, 1e-9 * (1.0 + ft.norm()));
      EXPECT_GE(ft.dot(bt), -1e-12);
      EXPECT_NEAR(
          b[3],
          std::clamp(f[3], -limited.limits.max_yaw_rate_radps, limited.limits.max_yaw_rate_radps),
          1e-12);
    }
    EXPECT_GT(free_over, 1000) << "the free field should exceed these limits often";
  }
}

}  // namespace
}  // namespace dvpf::core
