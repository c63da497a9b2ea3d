#include "dvpf/msg_codec/conversions.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "dvpf/core/nominal_model.hpp"

namespace dvpf::msg_codec {
namespace {

core::LatticeSpec small_spec() {
  core::LatticeSpec s;
  s.x = {-1.0, 1.0, 5};
  s.y = {-1.0, 1.0, 5};
  s.z = {0.0, 1.0, 3};
  s.yaw_bins = 4;
  return s;
}

// Tests that a dynamics model survives model -> message -> model.
TEST(ConversionsTest, TransitionModelRoundTrips) {
  const core::DynamicsModel m = core::nominal_dynamics_model(small_spec(), 0.1, 0.7);
  const msg::TransitionModel msg = to_msg(m, 7);
  EXPECT_EQ(msg.version, 7U);
  const core::DynamicsModel back = to_dynamics_model(msg);
  EXPECT_EQ(back.lattice, m.lattice);
  EXPECT_DOUBLE_EQ(back.dt_s, 0.1);
  EXPECT_DOUBLE_EQ(back.scale.vx_mps, m.scale.vx_mps);
  for (int a = 0; a < core::kNumActions; ++a) {
    for (int t = 0; t < core::kKernelTaps; ++t) {
      EXPECT_NEAR(back.transition.kernel(a)[t], m.transition.kernel(a)[t], 1e-12);
    }
  }
}

// Tests that a kernel that is not a distribution, a bad dt or a bad lattice is refused.
TEST(ConversionsTest, TransitionModelRejectsBadContent) {
  msg::TransitionModel m = to_msg(core::nominal_dynamics_model(small_spec(), 0.1, 0.5), 1);
  msg::TransitionModel bad = m;
  bad.kernels[0] += 0.5;
  EXPECT_THROW(to_dynamics_model(bad), ConversionError);
  bad = m;
  bad.dt_s = 0.0;
  EXPECT_THROW(to_dynamics_model(bad), ConversionError);
  bad = m;
  bad.lattice.yaw_bins = 1;
  EXPECT_THROW(to_dynamics_model(bad), ConversionError);
}

// Tests that a belief survives core -> message -> core (sorted, mass 1).
TEST(ConversionsTest, BeliefRoundTrips) {
  const core::Lattice lattice(small_spec());
  const core::SparseBelief b =
      core::SparseBelief::from_memberships(lattice.memberships({0.1, -0.3, 0.4, 0.2}));
  msg::Header h;
  h.stamp_ns = 42;
  const msg::SparseBelief m = to_msg(b, lattice, core::mean_state(lattice, b), h);
  EXPECT_EQ(m.header.stamp_ns, 42);
  EXPECT_NEAR(m.mean_x_m, 0.1, 1e-9);
  const core::SparseBelief back = to_core_belief(m, lattice);
  EXPECT_EQ(back.index, b.index);
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(back.prob[i], b.prob[i], 1e-12);
}

// Tests that inconsistent beliefs (sizes, lattice, indices, masses) are refused.
TEST(ConversionsTest, BeliefRejectsInconsistentMessages) {
  const core::Lattice lattice(small_spec());
  msg::SparseBelief m;
  m.lattice = to_msg(small_spec());
  m.indices = {1, 2};
  m.probabilities = {1.0};
  EXPECT_THROW(to_core_belief(m, lattice), ConversionError);  // sizes
  m.probabilities = {0.5, 0.5};
  EXPECT_NO_THROW(to_core_belief(m, lattice));
  msg::SparseBelief other = m;
  other.lattice.x_bins = 6;
  EXPECT_THROW(to_core_belief(other, lattice), ConversionError);  // lattice
  other = m;
  other.indices = {1, static_cast<std::uint32_t>(lattice.size())};
  EXPECT_THROW(to_core_belief(other, lattice), ConversionError);  // index range
  other = m;
  other.indices = {3, 3};
  EXPECT_THROW(to_core_belief(other, lattice), ConversionError);  // repeated
  other = m;
  other.probabilities = {0.5, 0.6};
  EXPECT_THROW(to_core_belief(other, lattice), ConversionError);  // mass
  other = m;
  other.probabilities = {1.5, -0.5};
  EXPECT_THROW(to_core_belief(other, lattice), ConversionError);  // negative
  other = m;
  other.indices.clear();
  other.probabilities.clear();
  EXPECT_THROW(to_core_belief(other, lattice), ConversionError);  // empty
}

// Tests that the estimate carries the mean, the velocity and a symmetric covariance.
TEST(ConversionsTest, EstimateOdometryHasMeanAndCovariance) {
  const core::Lattice lattice(small_spec());
  const core::SparseBelief b =
      core::SparseBelief::from_memberships(lattice.memberships({0.25, 0.0, 0.5, 0.0}));
  const core::State4 mean = core::mean_state(lattice, b);
  const msg::Odometry o =
      estimate_odometry(b, lattice, mean, {1.0, 2.0, 3.0, 4.0}, {}, "base_link");
  EXPECT_NEAR(o.x_m, 0.25, 1e-9);
  EXPECT_DOUBLE_EQ(o.vy_mps, 2.0);
  EXPECT_GT(o.covariance[0], 0.0);                     // x spread over two cells
  EXPECT_DOUBLE_EQ(o.covariance[1], o.covariance[4]);  // symmetric
}

}  // namespace
}  // namespace dvpf::msg_codec
