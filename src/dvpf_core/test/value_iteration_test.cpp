#include "dvpf/core/value_iteration.hpp"

#include <gtest/gtest.h>

#include "dvpf/testing/expect_throw.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace dvpf::core {
namespace {

// float32 storage: a Q is a sum of 81 float products of values up to |V|max, so the sweep
// matches a double reference to a few float ulps of max(|R|) + |V|max. This relative bound
// (to that scale) is ~40 float epsilons.
constexpr double kFloatRelTol = 5e-6;

LatticeSpec small_spec() {
  LatticeSpec spec;
  spec.x = {0.0, 1.9, 20};  // two x blocks with a tail: exercises the x edge handling
  spec.y = {0.0, 0.6, 4};
  spec.z = {0.0, 0.4, 3};
  spec.yaw_bins = 5;
  return spec;
}

// Naive double-precision reference of one synchronous Bellman backup (pull form).
void reference_sweep(const Lattice& lattice, const std::array<Kernel, kNumActions>& kernels,
                     double gamma, const std::vector<double>& r, std::vector<double>& q,
                     std::vector<double>& v, double soft_temperature = 0.0) {
  const std::size_t n = lattice.size();
  std::vector<double> v_new(n, -1e300);
  for (std::size_t s = 0; s < n; ++s) {
    const Coord4 c = lattice.coord(s);
    for (int a = 0; a < kNumActions; ++a) {
      double acc = 0.0;
      for (int k = 0; k < kKernelTaps; ++k) {
        const auto o = tap_offset(k);
        acc += kernels[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)] *
               v[lattice.neighbour(c, o[0], o[1], o[2], o[3])];
      }
      const std::size_t i = static_cast<std::size_t>(a) * n + s;
      q[i] = r[i] + gamma * acc;
      v_new[s] = std::max(v_new[s], q[i]);
    }
    if (soft_temperature > 0.0) {
      double sum = 0.0;
      for (int a = 0; a < kNumActions; ++a)
        sum += std::exp(q[static_cast<std::size_t>(a) * n + s] / soft_temperature);
      v_new[s] = soft_temperature * std::log(sum);
    }
  }
  v = v_new;
}

// Kernels that move one cell along the action's axis with probability p (else stay).
TransitionModel axis_model(double p) {
  std::array<Kernel, kNumActions> kernels{};
  for (int a = 0; a < kNumActions; ++a) {
    Kernel k{};
    std::array<int, 4> off{0, 0, 0, 0};
    off[static_cast<std::size_t>(action_axis(a))] = action_sign(a);
    k[kCentreTap] = 1.0 - p;
    k[static_cast<std::size_t>(tap_index(off[0], off[1], off[2], off[3]))] += p;
    kernels[static_cast<std::size_t>(a)] = k;
  }
  return TransitionModel::from_kernels(kernels);
}

class ValueIterationTest : public ::testing::Test {
 protected:
  Lattice lattice_{small_spec()};
};

// Tests that sweeps from a random warm start match the naive double reference.
TEST_F(ValueIterationTest, SweepMatchesNaiveReference) {
  const TransitionModel model = TransitionModel::random(7, 1.0);
  ValueIterationOptions options;
  options.gamma = 0.9;
  ValueIteration vi(lattice_, model, options);
  const std::size_t n = lattice_.size();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v0(n);
  for (auto& x : v0) x = u(rng);
  for (auto& x : vi.reward()) x = u(rng);
  vi.set_value(v0);

  std::vector<double> r(vi.reward().begin(), vi.reward().end());
  std::vector<double> q(kNumActions * n), v(v0.begin(), v0.end());
  for (int it = 0; it < 3; ++it) {
    vi.sweep();
    reference_sweep(lattice_, model.kernels(), options.gamma, r, q, v);
    double scale = 0.0;
    for (double x : v) scale = std::max(scale, std::abs(x));
    scale += 1.0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      ASSERT_NEAR(vi.q()[i], q[i], kFloatRelTol * scale) << "sweep " << it << " element " << i;
    }
    for (std::size_t s = 0; s < n; ++s) ASSERT_NEAR(vi.value()[s], v[s], kFloatRelTol * scale);
  }
}

// Tests that every sweep-kernel variant this build and CPU have gives the scalar kernel's Q and
// V (bit-identical when the build has FMA: every variant then contracts alike; within float
// rounding otherwise, where only the AVX2 / AVX-512 variants fuse), on x rows of a block and a
// tail, with the hard and the soft backup; that a variant the CPU or build lacks is refused
// naming it; and that auto and build are always there.
TEST_F(ValueIterationTest, EveryKernelVariantGivesTheSameFloats) {
  const TransitionModel model = TransitionModel::random(11, 1.0);
  const Lattice& lattice = lattice_;  // x rows of 20: one full 16-float block and a tail
  for (const double soft : {0.0, 0.5}) {
    SCOPED_TRACE("soft_temperature " + std::to_string(soft));
    const auto run = [&](SweepKernel k) {
      ValueIterationOptions options;
      options.gamma = 0.9;
      options.soft_temperature = soft;
      options.kernel = k;
      ValueIteration vi(lattice, model, options);
      std::mt19937_64 rng(5);
      std::uniform_real_distribution<float> u(-1.0f, 1.0f);
      std::vector<float> v0(lattice.size());
      for (auto& x : v0) x = u(rng);
      for (auto& x : vi.reward()) x = u(rng);
      vi.set_value(v0);
      for (int it = 0; it < 4; ++it) vi.sweep();
      std::vector<float> out(vi.q().begin(), vi.q().end());
      out.insert(out.end(), vi.value().begin(), vi.value().end());
      return out;
    };
    const std::vector<float> reference = run(SweepKernel::kScalar);
    int compared = 0;
    for (const SweepKernel k :
         {SweepKernel::kAuto, SweepKernel::kBuild, SweepKernel::kAvx2, SweepKernel::kAvx512}) {
      SCOPED_TRACE(std::string(to_string(k)));
      if (!sweep_kernel_available(k)) {
        ValueIterationOptions options;
        options.kernel = k;
        const std::string what = dvpf::testing::error_of<std::invalid_argument>(
            [&] { ValueIteration vi(lattice, model, options); });
        EXPECT_NE(what.find("kernel = " + std::string(to_string(k))), std::string::npos) << what;
        continue;
      }
      const std::vector<float> got = run(k);
      ASSERT_EQ(got.size(), reference.size());
      for (std::size_t i = 0; i < got.size(); ++i) {
#if defined(__FMA__)
        ASSERT_EQ(got[i], reference[i]) << "element " << i;
#else
        ASSERT_NEAR(got[i], reference[i], kFloatRelTol * (std::abs(double{reference[i]}) + 1.0))
            << "element " << i;
#endif
      }
      ++compared;
    }
    std::cout << "[measured] sweep kernels equal to scalar: " << compared << " (auto, build"
              << (sweep_kernel_available(SweepKernel::kAvx2) ? ", avx2" : "")
              << (sweep_kernel_available(SweepKernel::kAvx512) ? ", avx512" : "") << ")\n";
    EXPECT_GE(compared, 2);  // auto and build always
  }
}

// Tests that the soft (log-sum-exp) backup matches the naive double reference, and that it
// lies between max_a Q and max_a Q + tau log 8.
TEST_F(ValueIterationTest, SoftBackupMatchesNaiveReference) {
  const TransitionModel model = TransitionModel::random(5, 1.0);
  ValueIterationOptions options;
  options.gamma = 0.9;
  options.soft_temperature = 0.7;
  ValueIteration vi(lattice_, model, options);
  const std::size_t n = lattice_.size();
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v0(n);
  for (auto& x : v0) x = u(rng);
  for (auto& x : vi.reward()) x = u(rng);
  vi.set_value(v0);
  std::vector<double> r(vi.reward().begin(), vi.reward().end());
  std::vector<double> q(kNumActions * n), v(v0.begin(), v0.end());
  for (int it = 0; it < 3; ++it) {
    vi.sweep();
    reference_sweep(lattice_, model.kernels(), options.gamma, r, q, v, options.soft_temperature);
    double scale = 0.0;
    for (double x : v) scale = std::max(scale, std::abs(x));
    scale += 1.0;
    for (std::size_t s = 0; s < n; ++s) {
      ASSERT_NEAR(vi.value()[s], v[s], kFloatRelTol * scale) << "sweep " << it << " cell " << s;
      double qmax = -1e300;
      for (int a = 0; a < kNumActions; ++a)
        qmax = std::max(qmax, static_cast<double>(vi.q()[static_cast<std::size_t>(a) * n + s]));
      ASSERT_GE(static_cast<double>(vi.value()[s]), qmax - 1e-5);
      ASSERT_LE(static_cast<double>(vi.value()[s]),
                qmax + options.soft_temperature * std::log(8.0) + 1e-5);
    }
  }
  options.soft_temperature = -1.0;
  EXPECT_THROW(ValueIteration(lattice_, model, options), std::invalid_argument);
}

// Tests that adjoint() is the exact transpose of the backup's expectation, boundary clamps
// and yaw wrap included: <adjoint(w), V> = sum_{s, a} w(s, a) (Q(s, a) - R(s, a)) for random
// w and V, on lattices with two-cell axes (every outward tap folds onto an edge cell), with
// dense random kernels, sparse axis kernels, and 1 or 2 threads (bit-identical).
TEST(ValueIterationAdjointTest, IsTheTransposeOfTheBackup) {
  std::vector<LatticeSpec> specs{small_spec()};
  LatticeSpec thin;
  thin.x = {0.0, 0.1, 2};
  thin.y = {0.0, 0.1, 2};
  thin.z = {0.0, 0.2, 3};
  thin.yaw_bins = 3;
  specs.push_back(thin);
  LatticeSpec narrow_x = small_spec();
  narrow_x.x = {0.0, 0.1, 2};
  specs.push_back(narrow_x);
  for (const LatticeSpec& spec : specs) {
    const Lattice lattice(spec);
    const std::size_t n = lattice.size();
    for (const TransitionModel& model : {TransitionModel::random(3, 1.0), axis_model(0.7)}) {
      std::vector<std::vector<float>> outs;
      for (int threads : {1, 2}) {
        ValueIterationOptions options;
        options.gamma = 0.8;
        options.threads = threads;
        ValueIteration vi(lattice, model, options);
        std::mt19937_64 rng(9);
        std::uniform_real_distribution<float> u(-1.0f, 1.0f);
        std::vector<float> v(n), w(kNumActions * n), out(n);
        for (float& x : v) x = u(rng);
        for (float& x : w) x = u(rng);
        vi.set_value(v);
        vi.sweep();  // R = 0: Q(s, a) = gamma (T_a V)(s)
        double lhs = 0.0, rhs = 0.0, scale = 0.0;
        for (std::size_t i = 0; i < w.size(); ++i) {
          rhs += static_cast<double>(w[i]) * static_cast<double>(vi.q()[i]);
          scale += std::abs(static_cast<double>(w[i]) * static_cast<double>(vi.q()[i]));
        }
        vi.adjoint(w, out);
        for (std::size_t s = 0; s < n; ++s)
          lhs += static_cast<double>(out[s]) * static_cast<double>(v[s]);
        EXPECT_NEAR(lhs, rhs, 1e-5 * scale)
            << "lattice of " << n << " cells, " << threads << " threads";
        outs.push_back(out);
      }
      EXPECT_EQ(outs[0], outs[1]);
    }
  }
}

// Tests that adjoint() rejects buffers of the wrong size, naming both sizes.
TEST_F(ValueIterationTest, AdjointRejectsBadSizes) {
  ValueIteration vi(lattice_, axis_model(0.5));
  std::vector<float> w(kNumActions * lattice_.size()), out(lattice_.size() - 1);
  try {
    vi.adjoint(w, out);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("out " + std::to_string(out.size())), std::string::npos)
        << e.what();
  }
}

// Tests that the result is bit-identical for 1, 2 and 3 worker threads.
TEST_F(ValueIterationTest, DeterministicAcrossThreadCounts) {
  const TransitionModel model = TransitionModel::random(11, 1.0);
  std::vector<std::vector<float>> results;
  for (int threads : {1, 2, 3}) {
    ValueIterationOptions options;
    options.threads = threads;
    ValueIteration vi(lattice_, model, options);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (auto& x : vi.reward()) x = u(rng);
    vi.solve(20);
    results.emplace_back(vi.q().begin(), vi.q().end());
  }
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(results[0], results[2]);
}

// Tests that a deterministic corridor reaches the known optimum V*(s) = gamma^d(s) / (1 - gamma)
// with d the shortest number of moves to the goal (yaw circular), and that sparse kernels skip
// tap groups.
TEST_F(ValueIterationTest, DeterministicCorridorReachesKnownOptimum) {
  const double gamma = 0.9;
  ValueIterationOptions options;
  options.gamma = gamma;
  options.tolerance = 1e-6;
  ValueIteration vi(lattice_, axis_model(1.0), options);
  EXPECT_EQ(vi.active_tap_groups(), 7);  // centre, +-y, +-z, +-yaw
  const Coord4 goal{lattice_.nx() - 1, 0, 0, 0};
  const std::size_t g = lattice_.index(goal);
  for (int a = 0; a < kNumActions; ++a)
    vi.reward()[static_cast<std::size_t>(a) * lattice_.size() + g] = 1.0f;
  const auto result = vi.solve();
  EXPECT_TRUE(result.converged);
  for (std::size_t s = 0; s < lattice_.size(); ++s) {
    const Coord4 c = lattice_.coord(s);
    const int dyaw = std::abs(c[3] - goal[3]);
    const int d = std::abs(c[0] - goal[0]) + std::abs(c[1] - goal[1]) + std::abs(c[2] - goal[2]) +
                  std::min(dyaw, lattice_.nyaw() - dyaw);
    const double expected = std::pow(gamma, d) / (1.0 - gamma);
    ASSERT_NEAR(vi.value()[s], expected, 1e-4) << "cell " << s;
  }
  // The greedy action at the start of the corridor moves +x.
  const std::size_t start = lattice_.index({0, 0, 0, 0});
  int best = 0;
  for (int a = 1; a < kNumActions; ++a) {
    if (vi.q(a)[start] > vi.q(best)[start]) best = a;
  }
  EXPECT_EQ(best, static_cast<int>(Action::kPosX));
}

// Tests that a warm start from a converged V converges in one sweep.
TEST_F(ValueIterationTest, WarmStartFromConvergedValueConvergesImmediately) {
  ValueIterationOptions options;
  options.tolerance = 1e-5;
  ValueIteration vi(lattice_, TransitionModel::random(2), options);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (auto& x : vi.reward()) x = u(rng);
  EXPECT_TRUE(vi.solve().converged);
  const std::vector<float> v(vi.value().begin(), vi.value().end());
  const std::vector<float> r(vi.reward().begin(), vi.reward().end());
  ValueIteration warm(lattice_, TransitionModel::random(2), options);
  std::copy(r.begin(), r.end(), warm.reward().begin());
  warm.set_value(v);
  const auto res = warm.solve();
  EXPECT_TRUE(res.converged);
  EXPECT_LE(res.iterations, 2);
}

// Tests that add_reward moves R and Q together.
TEST_F(ValueIterationTest, AddRewardUpdatesRewardAndQ) {
  ValueIteration vi(lattice_, TransitionModel::random(1));
  vi.sweep();
  const float q0 = vi.q(3)[17];
  vi.add_reward(17, 3, 0.25f);
  EXPECT_FLOAT_EQ(vi.reward(3)[17], 0.25f);
  EXPECT_FLOAT_EQ(vi.q(3)[17], q0 + 0.25f);
}

// Tests that dropped taps are renormalised.
TEST_F(ValueIterationTest, TapToleranceDropsAndRenormalises) {
  ValueIterationOptions options;
  options.tap_tolerance = 1e-2;
  ValueIteration vi(lattice_, TransitionModel::random(4, 2.0), options);
  for (int a = 0; a < kNumActions; ++a) {
    double sum = 0.0;
    for (double t : vi.effective_kernel(a)) {
      EXPECT_TRUE(t == 0.0 || t >= 1e-2);
      sum += t;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

// Tests that bad options and inputs are rejected with messages naming them.
TEST_F(ValueIterationTest, RejectsBadArguments) {
  const TransitionModel m;
  const auto make = [&](ValueIterationOptions o) { ValueIteration vi(lattice_, m, o); };
  ValueIterationOptions o;
  o.gamma = 1.0;
  EXPECT_THROW(make(o), std::invalid_argument);
  o = {};
  o.gamma = std::nan("");
  EXPECT_THROW(make(o), std::invalid_argument);
  o = {};
  o.threads = 0;
  EXPECT_THROW(make(o), std::invalid_argument);
  o = {};
  o.max_iterations = 0;
  EXPECT_THROW(make(o), std::invalid_argument);
  o = {};
  o.tap_tolerance = 0.5;
  EXPECT_THROW(make(o), std::invalid_argument);
  ValueIteration vi(lattice_, m);
  std::vector<float> bad(lattice_.size() + 1, 0.0f);
  EXPECT_THROW(vi.set_value(bad), std::invalid_argument);
  bad.resize(lattice_.size());
  bad[3] = std::numeric_limits<float>::infinity();
  EXPECT_THROW(vi.set_value(bad), std::invalid_argument);
  EXPECT_THROW(vi.solve(0), std::invalid_argument);
}

}  // namespace
}  // namespace dvpf::core
