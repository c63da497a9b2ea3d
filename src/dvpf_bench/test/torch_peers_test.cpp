// The LibTorch peers of dvpf_bench compute what dvpf_core computes (small lattices, every
// edge a fold, yaw wrapping), so the benchmark compares like with like.
#include "dvpf/bench/torch_peers.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/core/value_iteration.hpp"

namespace dvpf::bench {
namespace {

core::LatticeSpec spec(int nx, int ny, int nz, int nyaw) {
  core::LatticeSpec s;
  s.x = {0.0, 0.1 * (nx - 1), nx};
  s.y = {0.0, 0.1 * (ny - 1), ny};
  s.z = {0.0, 0.1 * (nz - 1), nz};
  s.yaw_bins = nyaw;
  return s;
}

class TorchPeers : public ::testing::Test {
 protected:
  void SetUp() override { torch::set_num_threads(2); }
  std::mt19937_64 rng_{7};
  std::uniform_real_distribution<double> u_{0.0, 1.0};

  std::vector<double> random_belief(const core::Lattice& l) {
    std::vector<double> b(l.size());
    double total = 0.0;
    for (double& x : b) total += (x = u_(rng_));
    for (double& x : b) x /= total;
    return b;
  }
  core::Kernel random_kernel() {
    return core::TransitionModel::random(rng_(), 1.0).kernel(static_cast<int>(rng_() % 8));
  }
};

// Tests that the peer's dense prediction equals predict_dense to 1e-12 of the largest cell in
// float64 (and to float resolution in float32).
TEST_F(TorchPeers, DensePredictionEqualsOurs) {
  for (const auto& d : {std::array<int, 4>{9, 8, 5, 6}, std::array<int, 4>{2, 3, 2, 3}}) {
    const core::Lattice l(spec(d[0], d[1], d[2], d[3]));
    std::vector<double> b = random_belief(l), ours(l.size());
    const core::Kernel k = random_kernel();
    core::predict_dense(l, k, b, ours);
    const torch::Tensor t = lattice_view(l, std::span<double>(ours));
    const torch::Tensor peer = predict_dense(k, lattice_view(l, std::span<double>(b)));
    const double scale = t.abs().max().item<double>();
    EXPECT_LE((peer - t).abs().max().item<double>(), 1e-12 * scale) << l.describe();
    const torch::Tensor peer32 =
        predict_dense(k, lattice_view(l, std::span<double>(b)).to(torch::kFloat32));
    EXPECT_LE((peer32.to(torch::kFloat64) - t).abs().max().item<double>(), 1e-5 * scale);
  }
}

// Tests that the peer's dense correction equals correct_dense to 1e-12.
TEST_F(TorchPeers, DenseCorrectionEqualsOurs) {
  const core::Lattice l(spec(9, 8, 5, 6));
  const core::ObservationModel obs = core::ObservationModel::from_lattice(l, 0.5);
  std::vector<double> b = random_belief(l);
  torch::Tensor t = lattice_view(l, std::span<double>(b)).clone();
  const core::State4 o(0.31, 0.42, 0.17, 2.9);  // yaw near +pi: the wrap matters
  core::correct_dense(l, obs, o, b);
  ASSERT_TRUE(correct_dense(l, obs, o, t));
  EXPECT_LE((t - lattice_view(l, std::span<double>(b))).abs().max().item<double>(), 1e-12);
}

// Tests that one peer VI sweep gives the Q and residual of ValueIteration::sweep to float
// tolerance, for dense kernels from a random V.
TEST_F(TorchPeers, ValueIterationSweepEqualsOurs) {
  const core::Lattice l(spec(9, 7, 5, 6));
  core::ValueIterationOptions o;
  o.threads = 2;
  core::ValueIteration vi(l, core::TransitionModel::random(3, 0.7), o);
  std::uniform_real_distribution<float> uf(-1.0f, 1.0f);
  for (auto& r : vi.reward()) r = uf(rng_);
  std::vector<float> v0(l.size());
  for (auto& v : v0) v = uf(rng_);
  vi.set_value(v0);
  std::array<core::Kernel, core::kNumActions> kernels{};
  for (int a = 0; a < core::kNumActions; ++a) {
    kernels[static_cast<std::size_t>(a)] = vi.effective_kernel(a);
  }
  std::vector<float> r(vi.reward().begin(), vi.reward().end());
  const torch::Tensor rt = torch::from_blob(
      r.data(), {core::kNumActions, l.nyaw(), l.nz(), l.ny(), l.nx()}, torch::kFloat32);
  torch::Tensor v = lattice_view(l, std::span<float>(v0)).clone();
  VISweep peer(l, kernels, o.gamma);
  torch::Tensor q;
  const double res_peer = peer.sweep(rt, v, &q);
  const double res_ours = vi.sweep();
  std::vector<float> qo(vi.q().begin(), vi.q().end());
  const torch::Tensor qt = torch::from_blob(qo.data(), q.sizes(), torch::kFloat32);
  EXPECT_LE((q - qt).abs().max().item<double>(), 2e-6);
  EXPECT_NEAR(res_peer, res_ours, 2e-6);
  std::vector<float> vo(vi.value().begin(), vi.value().end());
  EXPECT_LE((v - lattice_view(l, std::span<float>(vo))).abs().max().item<double>(), 2e-6);
}

// Tests that the peer's sparse filter keeps the support of BeliefFilter and its probabilities
// to 1e-12 over 30 predict + correct steps.
TEST_F(TorchPeers, SparseFilterEqualsOurs) {
  const core::Lattice l(spec(12, 11, 6, 8));
  core::BeliefFilter::Options opt;
  opt.observation = core::ObservationModel::from_lattice(l, 0.4);
  opt.prune_threshold = 1e-10;
  core::BeliefFilter ours(l, opt);
  SparseFilter peer(l, opt);
  core::State4 s(0.05, 0.5, 0.25, 3.0);  // near the x edge and the yaw wrap
  ours.reset(s);
  peer.reset(ours.belief());
  const core::TransitionModel m = core::TransitionModel::random(4, 1.0);
  for (int step = 0; step < 30; ++step) {
    const core::Kernel k = m.kernel(step % 8);
    s += core::State4(-0.01, 0.02, 0.01, 0.1);
    s = l.clamp(s);
    ours.predict(k);
    peer.predict(k);
    ours.correct(s);
    ASSERT_TRUE(peer.correct(s));
    const core::SparseBelief pb = peer.belief();
    ASSERT_EQ(pb.index, ours.belief().index) << "step " << step;
    for (std::size_t i = 0; i < pb.size(); ++i) {
      ASSERT_NEAR(pb.prob[i], ours.belief().prob[i], 1e-12) << "step " << step;
    }
  }
}

}  // namespace
}  // namespace dvpf::bench
