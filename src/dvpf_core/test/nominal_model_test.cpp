#include "dvpf/core/nominal_model.hpp"

#include <gtest/gtest.h>

namespace dvpf::core {
namespace {

// Tests that basis action j of the nominal model moves along its axis by move_probability cells.
TEST(NominalModelTest, EachActionMovesAlongItsAxis) {
  const DynamicsModel m = nominal_dynamics_model(LatticeSpec{}, 0.0625, 0.6);
  for (int j = 0; j < kNumActions; ++j) {
    const Eigen::Vector4d off = m.transition.expected_offset_cells(j);
    for (int a = 0; a < 4; ++a) {
      const double want = a == action_axis(j) ? 0.6 * action_sign(j) : 0.0;
      EXPECT_NEAR(off[a], want, 1e-9) << "action " << j << " axis " << a;
    }
  }
}

// Tests that out-of-range probabilities and steps are refused.
TEST(NominalModelTest, RejectsBadArguments) {
  EXPECT_THROW(nominal_dynamics_model(LatticeSpec{}, 0.0625, 1.5), std::invalid_argument);
  EXPECT_THROW(nominal_dynamics_model(LatticeSpec{}, 0.0, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace dvpf::core
