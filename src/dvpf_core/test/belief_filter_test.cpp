#include "dvpf/core/belief_filter.hpp"

#include <cmath>
#include <numeric>
#include <random>
#include <regex>

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace dvpf::core {
namespace {

using testing::axis_kernels;
using testing::random_beta;
using testing::test_spec;

constexpr double kMassTol = 1e-9;

// Naive push-form reference: every cell, every tap, Lattice::neighbour for fold and wrap.
std::vector<double> naive_predict(const Lattice& l, const Kernel& k, const std::vector<double>& b) {
  std::vector<double> out(l.size(), 0.0);
  for (std::size_t i = 0; i < l.size(); ++i) {
    const Coord4 c = l.coord(i);
    for (int t = 0; t < kKernelTaps; ++t) {
      const auto o = tap_offset(t);
      out[l.neighbour(c, o[0], o[1], o[2], o[3])] += k[static_cast<std::size_t>(t)] * b[i];
    }
  }
  return out;
}

// Tests that every kernel of a random model is nonnegative and sums to 1.
TEST(TransitionModel, KernelsAreDistributions) {
  const TransitionModel m = TransitionModel::random(3, 2.0);
  for (int j = 0; j < kNumActions; ++j) {
    double s = 0.0;
    for (double v : m.kernel(j)) {
      EXPECT_GE(v, 0.0);
      s += v;
    }
    EXPECT_NEAR(s, 1.0, 1e-12);
  }
  std::mt19937_64 rng(1);
  const Kernel blended = m.blend(random_beta(rng));
  EXPECT_NEAR(std::accumulate(blended.begin(), blended.end(), 0.0), 1.0, 1e-12);
}

// Tests that from_kernels rejects kernels that are not distributions.
TEST(TransitionModel, FromKernelsValidates) {
  std::array<Kernel, kNumActions> k{};
  for (auto& kj : k) {
    kj.fill(0.0);
    kj[kCentreTap] = 1.0;
  }
  EXPECT_NO_THROW(TransitionModel::from_kernels(k));
  k[2][0] = -0.1;
  EXPECT_THROW(TransitionModel::from_kernels(k), std::invalid_argument);
  k[2][0] = 0.5;
  EXPECT_THROW(TransitionModel::from_kernels(k), std::invalid_argument);
}

// Tests the dense prediction against the naive reference, and mass conservation at the edges.
TEST(PredictDense, MatchesNaiveReferenceAndConservesMass) {
  const Lattice l(test_spec(6, 5, 4, 5));
  const TransitionModel m = TransitionModel::random(11, 1.5);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> b(l.size());
  for (double& v : b) v = u(rng);
  const double total = std::accumulate(b.begin(), b.end(), 0.0);
  for (double& v : b) v /= total;
  const Kernel k = m.blend(random_beta(rng));
  std::vector<double> out(l.size());
  predict_dense(l, k, b, out);
  const auto ref = naive_predict(l, k, b);
  for (std::size_t i = 0; i < l.size(); ++i) ASSERT_NEAR(out[i], ref[i], 1e-14) << "cell " << i;
  EXPECT_NEAR(std::accumulate(out.begin(), out.end(), 0.0), 1.0, 1e-12);
}

// Tests the vectorised dense prediction against the naive reference on lattices whose x
// length is shorter than, not a multiple of, and longer than the vector block and the x chunk
// (2, 3, 5, 13, 34, 300 cells), with every edge at a fold.
TEST(PredictDense, MatchesNaiveReferenceForEveryRowLength) {
  const TransitionModel m = TransitionModel::random(7, 1.5);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& dims : {std::array<int, 4>{2, 2, 2, 3}, std::array<int, 4>{3, 4, 2, 3},
                           std::array<int, 4>{5, 3, 3, 4}, std::array<int, 4>{13, 4, 3, 5},
                           std::array<int, 4>{34, 5, 4, 3}, std::array<int, 4>{300, 3, 2, 3}}) {
    const Lattice l(test_spec(dims[0], dims[1], dims[2], dims[3]));
    std::vector<double> b(l.size());
    for (double& v : b) v = u(rng);
    const Kernel k = m.blend(random_beta(rng));
    std::vector<double> out(l.size());
    predict_dense(l, k, b, out);
    const auto ref = naive_predict(l, k, b);
    for (std::size_t i = 0; i < l.size(); ++i) {
      ASSERT_NEAR(out[i], ref[i], 1e-14) << l.describe() << " cell " << i;
    }
  }
}

// Tests that the multithreaded prediction is bit-identical to predict_dense for 1, 2, 3 and 5
// threads (more threads than some lattices have rows), call after call.
TEST(DensePredictor, BitIdenticalForEveryThreadCount) {
  const TransitionModel m = TransitionModel::random(9, 1.0);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& dims : {std::array<int, 4>{34, 9, 5, 4}, std::array<int, 4>{7, 2, 2, 3}}) {
    const Lattice l(test_spec(dims[0], dims[1], dims[2], dims[3]));
    std::vector<double> b(l.size());
    for (double& v : b) v = u(rng);
    std::vector<double> ref(l.size()), out(l.size());
    for (int threads : {1, 2, 3, 5}) {
      DensePredictor predictor(l, threads);
      EXPECT_EQ(predictor.threads(), threads);
      for (int call = 0; call < 3; ++call) {
        const Kernel k = m.blend(random_beta(rng));
        predict_dense(l, k, b, ref);
        std::fill(out.begin(), out.end(), -1.0);
        predictor.predict(k, b, out);
        for (std::size_t i = 0; i < l.size(); ++i) {
          ASSERT_EQ(out[i], ref[i]) << l.describe() << " threads " << threads << " cell " << i;
        }
      }
    }
  }
}

// Tests that the dense prediction rejects bad arguments, naming them.
TEST(DensePredictor, RejectsBadArguments) {
  const Lattice l(test_spec(4, 4, 3, 3));
  const Kernel k = TransitionModel().kernel(0);
  std::vector<double> b(l.size(), 0.0), out(l.size(), 0.0), small(l.size() - 1, 0.0);
  EXPECT_THROW(DensePredictor(l, 0), std::invalid_argument);
  DensePredictor predictor(l, 2);
  try {
    predictor.predict(k, small, out);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("input has 143 cells, lattice 144")))
        << e.what();
  }
  EXPECT_THROW(predictor.predict(k, b, small), std::invalid_argument);
  EXPECT_THROW(predictor.predict(k, b, b), std::invalid_argument);
  std::vector<double> both(2 * l.size(), 0.0);
  const std::span<const double> in(both.data(), l.size());
  const std::span<double> overlapping(both.data() + 1, l.size());
  EXPECT_THROW(predict_dense(l, k, in, overlapping), std::invalid_argument);
  EXPECT_NO_THROW(predict_dense(l, k, in, std::span<double>(both.data() + l.size(), l.size())));
}

// Tests that motion in yaw wraps around the circle.
TEST(PredictDense, YawIsCircular) {
  const Lattice l(test_spec(3, 3, 3, 6));
  const TransitionModel m = axis_kernels(1.0, 0.0);
  std::vector<double> b(l.size(), 0.0);
  std::vector<double> out(l.size(), 0.0);
  b[l.index({1, 1, 1, 0})] = 1.0;
  Beta minus_yaw{};
  minus_yaw[static_cast<std::size_t>(Action::kNegYaw)] = 1.0;
  predict_dense(l, m.blend(minus_yaw), b, out);
  EXPECT_NEAR(out[l.index({1, 1, 1, 5})], 1.0, 1e-12);
}

// Tests the sparse filter against the dense path over a trajectory of predict + correct steps,
// and that the mass stays 1 after every step.
TEST(BeliefFilter, SparseMatchesDenseAndConservesMass) {
  const Lattice l(test_spec(9, 8, 6, 8));
  BeliefFilter::Options opt;
  opt.observation = ObservationModel::from_lattice(l, 0.5);
  opt.prune_threshold = 1e-13;
  BeliefFilter filter(l, opt);
  const TransitionModel m = axis_kernels(0.6, 0.1);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.03);
  State4 s(0.4, 0.35, 0.25, 0.3);
  filter.reset(s);
  std::vector<double> dense(l.size()), pred(l.size());
  filter.belief().to_dense(dense);
  for (int step = 0; step < 40; ++step) {
    const Beta beta = random_beta(rng);
    const Kernel k = m.blend(beta);
    const Eigen::Vector4d off = m.expected_offset_cells(beta);
    for (int a = 0; a < 4; ++a) s[a] += off[a] * l.cell(a) + noise(rng);
    s = l.clamp(s);
    filter.predict(k);
    EXPECT_NEAR(filter.belief().mass(), 1.0, kMassTol) << "after predict " << step;
    const auto r = filter.correct(s);
    EXPECT_FALSE(r.reinitialised);
    EXPECT_NEAR(filter.belief().mass(), 1.0, kMassTol) << "after correct " << step;
    predict_dense(l, k, dense, pred);
    correct_dense(l, opt.observation, s, pred);
    dense.swap(pred);
    std::vector<double> sparse_dense(l.size());
    filter.belief().to_dense(sparse_dense);
    double max_diff = 0.0;
    for (std::size_t i = 0; i < l.size(); ++i) {
      max_diff = std::max(max_diff, std::abs(sparse_dense[i] - dense[i]));
    }
    ASSERT_LT(max_diff, 1e-6) << "step " << step;
    EXPECT_LT(filter.belief().size(), l.size() / 4) << "support should stay small";
  }
}

// Tests that an observation where the prediction has no mass re-initialises the belief
// from the observation instead of dividing by zero.
TEST(BeliefFilter, FarObservationReinitialises) {
  const Lattice l(test_spec(10, 10, 5, 8));
  BeliefFilter::Options opt;
  opt.observation = ObservationModel::from_lattice(l, 0.3);
  BeliefFilter filter(l, opt);
  filter.reset(State4(0.1, 0.1, 0.1, 0.0));
  filter.predict(axis_kernels(0.5, 0.0).kernel(0));
  const State4 far(0.85, 0.8, 0.3, 2.0);
  const auto r = filter.correct(far);
  EXPECT_TRUE(r.reinitialised);
  EXPECT_NEAR(filter.belief().mass(), 1.0, kMassTol);
  for (double p : filter.belief().prob) EXPECT_TRUE(std::isfinite(p));
  EXPECT_LT(Lattice::difference(filter.mean(), far).head<3>().norm(), 1e-9);
  // The dense path does the same.
  std::vector<double> dense(l.size(), 0.0);
  dense[0] = 1.0;
  EXPECT_TRUE(correct_dense(l, opt.observation, far, dense).reinitialised);
  EXPECT_NEAR(std::accumulate(dense.begin(), dense.end(), 0.0), 1.0, kMassTol);
}

// Tests the correction in the log domain: a very sharp observation model does not underflow.
TEST(BeliefFilter, SharpObservationModelDoesNotUnderflow) {
  const Lattice l(test_spec(8, 8, 4, 8));
  BeliefFilter::Options opt;
  opt.observation = ObservationModel::from_lattice(l, 1e-3);
  opt.observation.gate_sigma = 1e9;
  BeliefFilter filter(l, opt);
  filter.reset(State4(0.33, 0.33, 0.15, 0.1));
  filter.predict(axis_kernels(0.5, 0.2).kernel(2));
  const auto r = filter.correct(State4(0.34, 0.37, 0.15, 0.1));
  EXPECT_FALSE(r.reinitialised);
  EXPECT_NEAR(filter.belief().mass(), 1.0, kMassTol);
}

// Tests that bad inputs are rejected with clear errors.
TEST(BeliefFilter, RejectsBadInputs) {
  const Lattice l(test_spec(4, 4, 4, 4));
  BeliefFilter::Options opt;
  opt.observation.covariance = -Eigen::Matrix4d::Identity();
  EXPECT_THROW(BeliefFilter(l, opt), std::invalid_argument);
  opt.observation = ObservationModel::from_lattice(l);
  BeliefFilter filter(l, opt);
  filter.reset(State4(0.1, 0.1, 0.1, 0.0));
  EXPECT_THROW(filter.correct(State4(std::nan(""), 0, 0, 0)), std::invalid_argument);
  SparseBelief bad;
  bad.index = {1, 2};
  bad.prob = {1.0};
  EXPECT_THROW(filter.reset(bad), std::invalid_argument);
  bad.prob = {0.5, 0.6};
  EXPECT_THROW(filter.reset(bad), std::invalid_argument);
  bad.index = {1, static_cast<std::uint32_t>(l.size())};
  bad.prob = {0.5, 0.5};
  EXPECT_THROW(filter.reset(bad), std::invalid_argument);
  // The filter still works after rejected input.
  filter.predict(axis_kernels(0.5, 0.0).kernel(0));
  EXPECT_NEAR(filter.belief().mass(), 1.0, kMassTol);
}

}  // namespace
}  // namespace dvpf::core
