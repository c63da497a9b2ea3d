#include "dvpf/core/action_basis.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace dvpf::core {
namespace {

// Tests beta on the basis directions and on a mixed velocity, with per-axis scaling.
TEST(ActionBasis, BetaOfMixedVelocity) {
  const ActionBasis basis({2.0, 1.0, 1.0, 0.5});
  const Beta b = basis.beta(Velocity4(2.0, -1.0, 0.0, 0.5));  // scaled (1, -1, 0, 1)
  EXPECT_NEAR(b[0], 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(b[1], 0.0, 1e-12);
  EXPECT_NEAR(b[2], 0.0, 1e-12);
  EXPECT_NEAR(b[3], 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(b[6], 1.0 / 3.0, 1e-12);
  double sum = 0.0;
  for (double v : b) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_EQ(ActionBasis::dominant(basis.beta(Velocity4(0, 0, -3, 0))), 5);
}

// Tests that velocity(beta, |a|_1) inverts beta(a).
TEST(ActionBasis, InverseMapRecoversTheVelocity) {
  const ActionBasis basis({1.5, 1.5, 0.7, 1.2});
  for (const Velocity4& v :
       {Velocity4(0.3, -1.2, 0.4, -0.9), Velocity4(-2, 0, 0, 0), Velocity4(0, 0, 0, 3)}) {
    const Velocity4 back = basis.velocity(basis.beta(v), basis.scaled_l1(v));
    EXPECT_LT((back - v).norm(), 1e-12);
  }
}

// Tests the documented zero-action rule: uniform mix, no NaN.
TEST(ActionBasis, ZeroAndTinyActionsAreUniform) {
  const ActionBasis basis({1, 1, 1, 1});
  for (const Velocity4& v : {Velocity4(0, 0, 0, 0), Velocity4(1e-12, -1e-12, 0, 0)}) {
    const Beta b = basis.beta(v);
    for (double x : b) EXPECT_DOUBLE_EQ(x, 1.0 / 8.0);
  }
}

// Tests the edge-case table of bad inputs.
TEST(ActionBasis, RejectsBadInputs) {
  EXPECT_THROW(ActionBasis({0.0, 1, 1, 1}), std::invalid_argument);
  EXPECT_THROW(ActionBasis({1, -1, 1, 1}), std::invalid_argument);
  EXPECT_THROW(ActionBasis({1, 1, std::nan(""), 1}), std::invalid_argument);
  const ActionBasis basis({1, 1, 1, 1});
  EXPECT_THROW(basis.beta(Velocity4(std::nan(""), 0, 0, 0)), std::invalid_argument);
  EXPECT_THROW(basis.beta(Velocity4(0, 0, INFINITY, 0)), std::invalid_argument);
}

// Tests that from_lattice gives one cell per step on each axis.
TEST(ActionScale, FromLatticeIsOneCellPerStep) {
  const Lattice l(LatticeSpec{});
  const ActionScale s = ActionScale::from_lattice(l, 0.0625);
  EXPECT_NEAR(s.vx_mps * 0.0625, l.cell(0), 1e-12);
  EXPECT_NEAR(s.yaw_rate_radps * 0.0625, l.cell(3), 1e-12);
  EXPECT_THROW(ActionScale::from_lattice(l, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace dvpf::core
