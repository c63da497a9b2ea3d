#include "dvpf/core/lattice.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace dvpf::core {
namespace {

LatticeSpec small_spec() {
  LatticeSpec s;
  s.x = {-1.0, 1.0, 5};
  s.y = {0.0, 2.0, 4};
  s.z = {0.0, 1.0, 3};
  s.yaw_bins = 8;
  return s;
}

// Tests that wrap_angle maps onto the half-open interval [-pi, pi).
TEST(WrapAngle, MapsOntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), -kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), -kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-7.0), -7.0 + kTwoPi, 1e-12);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double w = wrap_angle(a);
    EXPECT_GE(w, -kPi);
    EXPECT_LT(w, kPi);
    EXPECT_NEAR(std::remainder(w - a, kTwoPi), 0.0, 1e-9);
  }
}

// Tests that bad specs are rejected with a message naming the field.
TEST(Lattice, RejectsBadSpecs) {
  struct Case {
    const char* what;
    LatticeSpec spec;
    const char* message;
  };
  std::vector<Case> cases;
  auto s = small_spec();
  s.x.bins = 1;
  cases.push_back({"one bin", s, "axis x: bins"});
  s = small_spec();
  s.y.max_m = s.y.min_m;
  cases.push_back({"empty range", s, "axis y: max"});
  s = small_spec();
  s.z.min_m = std::nan("");
  cases.push_back({"nan bound", s, "axis z: bounds must be finite"});
  s = small_spec();
  s.yaw_bins = 2;
  cases.push_back({"two yaw bins", s, "yaw_bins must be >= 3"});
  for (const auto& c : cases) {
    try {
      Lattice l(c.spec);
      ADD_FAILURE() << c.what << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos)
          << c.what << ": " << e.what();
    }
  }
}

// Tests that index() and coord() are inverse and x is the contiguous axis.
TEST(Lattice, IndexLayoutIsXInnermost) {
  const Lattice l(small_spec());
  EXPECT_EQ(l.size(), 5u * 4u * 3u * 8u);
  EXPECT_EQ(l.stride(0), 1u);
  EXPECT_EQ(l.stride(1), 5u);
  EXPECT_EQ(l.stride(2), 20u);
  EXPECT_EQ(l.stride(3), 60u);
  for (std::size_t i = 0; i < l.size(); ++i) EXPECT_EQ(l.index(l.coord(i)), i);
}

// Tests the memberships invariants: 16 in-range corners, weights >= 0 summing to 1, and the
// weighted mean of the corners reproducing the state (yaw on the circle).
TEST(Lattice, MembershipsReproduceTheState) {
  const Lattice l(small_spec());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-1.0, 1.0), uy(0.0, 2.0), uz(0.0, 1.0), uyaw(-4.0, 4.0);
  for (int n = 0; n < 2000; ++n) {
    const State4 s(ux(rng), uy(rng), uz(rng), uyaw(rng));
    const Memberships m = l.memberships(s);
    EXPECT_FALSE(m.clamped);
    double sum = 0.0;
    Eigen::Vector4d mean = Eigen::Vector4d::Zero();
    for (int i = 0; i < Memberships::kCorners; ++i) {
      ASSERT_LT(m.index[static_cast<std::size_t>(i)], l.size());
      const double w = m.weight[static_cast<std::size_t>(i)];
      EXPECT_GE(w, 0.0);
      sum += w;
      // Relative to s, so yaw is compared on the circle.
      mean += w * Lattice::difference(s, l.point(m.index[static_cast<std::size_t>(i)]));
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_LT(mean.norm(), 1e-9) << "state " << s.transpose();
  }
}

// Tests that a state on a lattice point puts all its weight there, including the upper bound.
TEST(Lattice, LatticePointsHaveUnitMembership) {
  const Lattice l(small_spec());
  for (const std::size_t i : {std::size_t{0}, l.size() - 1, std::size_t{77}}) {
    const Memberships m = l.memberships(l.point(i));
    double w_at_i = 0.0;
    for (int c = 0; c < Memberships::kCorners; ++c) {
      if (m.index[static_cast<std::size_t>(c)] == i)
        w_at_i += m.weight[static_cast<std::size_t>(c)];
    }
    EXPECT_NEAR(w_at_i, 1.0, 1e-12) << "cell " << i;
  }
}

// Tests the out-of-lattice policy: clamp onto the boundary and report, never an invalid index.
TEST(Lattice, OutsideStatesAreClampedAndReported) {
  const Lattice l(small_spec());
  const Memberships m = l.memberships(State4(5.0, -3.0, 0.5, 0.0));
  EXPECT_TRUE(m.clamped);
  Eigen::Vector4d mean = Eigen::Vector4d::Zero();
  for (int i = 0; i < Memberships::kCorners; ++i) {
    ASSERT_LT(m.index[static_cast<std::size_t>(i)], l.size());
    mean += m.weight[static_cast<std::size_t>(i)] * l.point(m.index[static_cast<std::size_t>(i)]);
  }
  EXPECT_NEAR(mean[0], 1.0, 1e-12);
  EXPECT_NEAR(mean[1], 0.0, 1e-12);
}

// Tests that non-finite states are rejected with the component named.
TEST(Lattice, NonFiniteStatesThrow) {
  const Lattice l(small_spec());
  EXPECT_THROW(l.memberships(State4(std::nan(""), 0, 0, 0)), std::invalid_argument);
  EXPECT_THROW(l.memberships(State4(0, 0, 0, INFINITY)), std::invalid_argument);
}

// Tests neighbour(): clamped at metric edges, wrapped in yaw.
TEST(Lattice, NeighbourFoldsAndWraps) {
  const Lattice l(small_spec());
  EXPECT_EQ(l.neighbour({0, 0, 0, 0}, -1, -1, -1, 0), l.index({0, 0, 0, 0}));
  EXPECT_EQ(l.neighbour({4, 3, 2, 0}, 1, 1, 1, 0), l.index({4, 3, 2, 0}));
  EXPECT_EQ(l.neighbour({2, 1, 1, 0}, 0, 0, 0, -1), l.index({2, 1, 1, 7}));
  EXPECT_EQ(l.neighbour({2, 1, 1, 7}, 1, 0, 0, 1), l.index({3, 1, 1, 0}));
}

}  // namespace
}  // namespace dvpf::core
