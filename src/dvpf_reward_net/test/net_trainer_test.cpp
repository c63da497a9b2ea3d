// Tests of Algorithm 1 with the reward network: the gradient of the whole chain against finite
// differences, and learning on small synthetic goal worlds that must beat a constant reward.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "dvpf/core/qmdp_policy.hpp"
#include "dvpf/reward_net/goal_task.hpp"
#include "dvpf/reward_net/net_trainer.hpp"
#include "test_features.hpp"

namespace dvpf::reward_net {
namespace {

double chain_loss(RewardNet& net, const torch::Tensor& x, core::ValueIteration& vi,
                  const std::vector<float>& v0, const std::vector<NetSample>& samples,
                  std::vector<double>* grad4) {
  const auto r3 = net->forward(x);
  vi.set_value(v0);
  broadcast_reward(r3, vi.lattice(), vi.reward());
  vi.sweep();
  std::vector<double> g(grad4 != nullptr ? 8 * vi.lattice().size() : 0, 0.0);
  const double loss = trajectory_loss(vi.q(), vi.lattice().size(), samples, 1.0, g);
  if (grad4 != nullptr) {
    r3.backward(reduce_reward_gradient(g, vi.lattice()));
    *grad4 = std::move(g);
  }
  return loss;
}

// Tests that the shipped gradient (dL/dR with V held fixed, summed over yaw, through the
// network's backward pass) matches central finite differences of network weight -> R -> Q ->
// loss on a tiny lattice, for weights of every layer.
TEST(NetTrainerTest, WholeChainGradientMatchesFiniteDifferences) {
  torch::set_num_threads(2);
  torch::manual_seed(5);
  const core::Lattice lattice(core::LatticeSpec{{0.0, 1.0, 5}, {0.0, 1.0, 4}, {0.0, 1.0, 3}, 3});
  GoalTaskOptions task;
  core::ValueIteration vi(lattice, goal_transition_model(task));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<float> v0(lattice.size());
  for (auto& v : v0) v = static_cast<float>(u(rng));
  std::vector<NetSample> samples;
  for (int t = 0; t < 12; ++t) {
    NetSample s;
    s.belief = core::SparseBelief::from_memberships(
        lattice.memberships(core::State4(u(rng), u(rng), u(rng), 6.0 * u(rng) - 3.0)));
    double sum = 0.0;
    for (auto& b : s.target) sum += (b = u(rng));
    for (auto& b : s.target) b /= sum;
    samples.push_back(s);
  }
  RewardNetOptions o;
  o.hidden = 4;
  RewardNet net(o);
  net->to(torch::kFloat64);
  const auto x = features_tensor(random_features(lattice, 3)).to(torch::kFloat64);
  net->zero_grad();
  std::vector<double> g4;
  chain_loss(net, x, vi, v0, samples, &g4);
  int checked = 0;
  for (auto& p : net->parameters()) {
    const auto grad = p.grad().clone();
    auto flat = p.data().view({-1});
    for (std::int64_t i = 0; i < flat.numel(); i += std::max<std::int64_t>(1, flat.numel() / 5)) {
      const double eps = 1e-3;
      torch::NoGradGuard ng;
      const double w = flat[i].item<double>();
      flat[i] = w + eps;
      const double lp = chain_loss(net, x, vi, v0, samples, nullptr);
      flat[i] = w - eps;
      const double lm = chain_loss(net, x, vi, v0, samples, nullptr);
      flat[i] = w;
      const double fd = (lp - lm) / (2.0 * eps);
      const double an = grad.view({-1})[i].item<double>();
      EXPECT_NEAR(an, fd, 2e-3 + 2e-2 * std::abs(fd)) << "parameter entry " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 20);
}

// weight -> R -> V, Q at the fixed point of value iteration (solved from zero to convergence)
// -> mean loss. With grad4: the fixed-point gradient (lambda converged; with_lambda false drops
// pi lambda, leaving the held-fixed g at the fixed point) through the network's backward pass.
double fixed_point_chain_loss(RewardNet& net, const torch::Tensor& x, core::ValueIteration& vi,
                              const std::vector<std::vector<NetSample>>& chunks, bool with_lambda,
                              std::vector<double>* grad4) {
  const auto r3 = net->forward(x);
  vi.reset();
  broadcast_reward(r3, vi.lattice(), vi.reward());
  const auto solved = vi.solve();
  EXPECT_TRUE(solved.converged) << solved.residual;
  const std::size_t n = vi.lattice().size();
  if (grad4 == nullptr) {
    double loss = 0.0;
    std::size_t m = 0;
    for (const auto& c : chunks) {
      loss += trajectory_loss(vi.q(), n, c, 1.0, {});
      m += c.size();
    }
    return loss / static_cast<double>(m);
  }
  std::vector<double> g(8 * n, 0.0);
  std::vector<float> lambda(n, 0.0F);
  const double loss = fixed_point_gradient(vi, chunks, 1.0, lambda, 400, g);
  if (!with_lambda) {
    std::size_t m = 0;
    for (const auto& c : chunks) m += c.size();
    std::fill(g.begin(), g.end(), 0.0);
    for (const auto& c : chunks) trajectory_loss(vi.q(), n, c, 1.0, g);
    for (auto& v : g) v /= static_cast<double>(m);
  }
  r3.backward(reduce_reward_gradient(g, vi.lattice()));
  *grad4 = std::move(g);
  return loss;
}

// Tests that the fixed-point gradient (NetTrainOptions::Gradient::kFixedPoint: dL/dR = g +
// pi lambda, summed over yaw, through the network's backward pass) matches central finite
// differences of network weight -> R -> fixed-point V and Q -> mean loss on a tiny lattice, for
// the soft and the hard backup, and that the check fails when pi lambda is dropped (the
// held-fixed gradient does not see how R moves V). The samples lie on three paths along +x
// and their targets favour +x, as a demonstration's do, so that V matters to the loss.
TEST(NetTrainerTest, FixedPointWholeChainGradientMatchesFiniteDifferences) {
  torch::set_num_threads(2);
  const core::Lattice lattice(core::LatticeSpec{{0.0, 1.4, 8}, {0.0, 0.6, 4}, {0.0, 0.4, 3}, 3});
  GoalTaskOptions task;
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::vector<NetSample>> chunks(3);
  for (auto& chunk : chunks) {
    const double y = u(rng), z = u(rng), yaw = 6.0 * u(rng) - 3.0;
    for (int t = 0; t < 6; ++t) {
      NetSample s;
      s.belief = core::SparseBelief::from_memberships(
          lattice.memberships(core::State4(0.05 + 0.2 * t + 0.05 * u(rng), 0.6 * y, 0.4 * z, yaw)));
      double sum = 0.0;
      for (auto& b : s.target) sum += (b = 0.1 * u(rng));
      s.target[0] += 1.0;
      for (auto& b : s.target) b /= sum + 1.0;
      chunk.push_back(s);
    }
  }
  for (const double soft : {1.0, 0.0}) {
    for (const bool with_lambda : {true, false}) {
      torch::manual_seed(7);
      core::ValueIterationOptions vo;
      vo.gamma = 0.95;
      vo.tolerance = 1e-7;
      vo.max_iterations = 5000;
      vo.soft_temperature = soft;
      core::ValueIteration vi(lattice, goal_transition_model(task), vo);
      RewardNetOptions o;
      o.hidden = 4;
      RewardNet net(o);
      net->to(torch::kFloat64);
      const auto x = features_tensor(random_features(lattice, 3)).to(torch::kFloat64);
      net->zero_grad();
      std::vector<double> g4;
      fixed_point_chain_loss(net, x, vi, chunks, with_lambda, &g4);
      // Relative L2 error of the analytic gradient over the checked entries.
      double err2 = 0.0, fd2 = 0.0;
      int checked = 0;
      for (auto& p : net->parameters()) {
        const auto grad = p.grad().clone();
        auto flat = p.data().view({-1});
        for (std::int64_t i = 0; i < flat.numel();
             i += std::max<std::int64_t>(1, flat.numel() / 5)) {
          // The hard backup's fixed point is piecewise linear in R: a smaller step crosses
          // fewer argmax switches.
          const double eps = soft > 0.0 ? 2e-3 : 5e-4;
          torch::NoGradGuard ng;
          const double w = flat[i].item<double>();
          flat[i] = w + eps;
          const double lp = fixed_point_chain_loss(net, x, vi, chunks, true, nullptr);
          flat[i] = w - eps;
          const double lm = fixed_point_chain_loss(net, x, vi, chunks, true, nullptr);
          flat[i] = w;
          const double fd = (lp - lm) / (2.0 * eps);
          const double an = grad.view({-1})[i].item<double>();
          if (std::getenv("DVPF_VERBOSE") != nullptr) {
            std::printf("soft %g lambda %d entry %ld: analytic %.6f fd %.6f\n", soft,
                        with_lambda ? 1 : 0, static_cast<long>(i), an, fd);
          }
          err2 += (an - fd) * (an - fd);
          fd2 += fd * fd;
          ++checked;
        }
      }
      EXPECT_GT(checked, 20);
      ASSERT_GT(fd2, 1e-4) << "the check must see a gradient";
      const double rel = std::sqrt(err2 / fd2);
      if (with_lambda) {
        EXPECT_LT(rel, 0.01) << "soft " << soft;
      } else {
        EXPECT_GT(rel, 0.03) << "soft " << soft << ": without pi lambda the check must fail";
      }
      RecordProperty(std::string(soft > 0.0 ? "soft" : "hard") +
                         (with_lambda ? "_relative_error" : "_relative_error_without_lambda"),
                     std::to_string(rel));
    }
  }
}

// A synthetic goal world on a small lattice: free known space, a red goal cell, a few blue
// obstacle cells, and a demonstration that steps cell by cell to the goal.
struct SynthWorld {
  FeatureGrid features;
  std::vector<core::Demonstration> demos;
  int gx = 0, gy = 0;
};

SynthWorld synth_world(const core::Lattice& lattice, double dt_s, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  SynthWorld w;
  FeatureGrid& g = w.features;
  g.nx = lattice.nx();
  g.ny = lattice.ny();
  g.nz = lattice.nz();
  g.data.assign(static_cast<std::size_t>(kFeatureChannels) * g.cells(), 0.0F);
  for (int iz = 0; iz < g.nz; ++iz)
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) g.data[g.offset(kKnown, ix, iy, iz)] = 1.0F;
  std::uniform_int_distribution<int> ux(0, g.nx - 1), uy(0, g.ny - 1);
  const int gx = ux(rng), gy = uy(rng), gz = 1;
  g.data[g.offset(kOccupancy, gx, gy, gz)] = 1.0F;
  g.data[g.offset(kRed, gx, gy, gz)] = 1.0F;
  for (int k = 0; k < 3; ++k) {
    const int ox = ux(rng), oy = uy(rng);
    if (ox == gx && oy == gy) continue;
    g.data[g.offset(kOccupancy, ox, oy, 0)] = 1.0F;
    g.data[g.offset(kBlue, ox, oy, 0)] = 0.8F;
  }
  w.gx = gx;
  w.gy = gy;
  std::bernoulli_distribution coin(0.5);
  for (int k = 0; k < 3; ++k) {
    int x = ux(rng), y = uy(rng);
    while (std::abs(x - gx) + std::abs(y - gy) < 4) {
      x = ux(rng);
      y = uy(rng);
    }
    core::Demonstration demo;
    demo.dt_s = dt_s;
    while (true) {
      demo.state.push_back(lattice.point(core::Coord4{x, y, gz, 1}));
      if (x == gx && y == gy) break;
      const bool move_x = (y == gy) || (x != gx && coin(rng));
      core::Velocity4 v = core::Velocity4::Zero();
      if (move_x) {
        const int d = gx > x ? 1 : -1;
        v[0] = d * lattice.cell(0) / dt_s;
        x += d;
      } else {
        const int d = gy > y ? 1 : -1;
        v[1] = d * lattice.cell(1) / dt_s;
        y += d;
      }
      demo.action.push_back(v);
    }
    w.demos.push_back(std::move(demo));
  }
  return w;
}

// The number of demonstrated states where the greedy action of Q(b) moves towards the goal
// (either axis that shortens the path counts).
int toward_goal_count(const std::vector<float>& q, const core::Lattice& lattice,
                      const SynthWorld& w, int* steps) {
  int right = 0;
  for (const auto& demo : w.demos) {
    for (std::size_t t = 0; t < demo.steps(); ++t) {
      const auto b = core::SparseBelief::from_memberships(lattice.memberships(demo.state[t]));
      const auto qb = core::belief_q(q, lattice.size(), b);
      const int best = static_cast<int>(std::max_element(qb.begin(), qb.end()) - qb.begin());
      const auto c = lattice.coord(b.index[0]);
      const bool ok = (best == 0 && w.gx > c[0]) || (best == 1 && w.gx < c[0]) ||
                      (best == 2 && w.gy > c[1]) || (best == 3 && w.gy < c[1]);
      right += ok ? 1 : 0;
      ++*steps;
    }
  }
  return right;
}

// Trains the network on some small worlds with `gradient` and checks that it predicts the
// expert's actions in novel worlds (disjoint seeds) far better than a constant reward does:
// replacing the network by a constant R makes it fail.
void learns_goal_directed_reward(NetTrainOptions::Gradient gradient, int epochs) {
  torch::set_num_threads(2);
  const core::Lattice lattice(core::LatticeSpec{{0.0, 1.8, 10}, {0.0, 1.8, 10}, {0.0, 0.6, 4}, 3});
  GoalTaskOptions task;
  task.dt_s = 0.25;
  const auto model = goal_transition_model(task);
  const core::ActionBasis basis(core::ActionScale::from_lattice(lattice, task.dt_s));
  NetTrainOptions o;
  o.gradient = gradient;
  o.epochs = epochs;
  o.learning_rate = 1e-2;
  o.sweeps_per_trajectory = 1;
  o.net.reward_bound = 5.0;
  o.temperature = 1.0;
  o.vi.gamma = 0.95;
  o.seed = 3;
  std::vector<TrainWorld> train;
  for (std::uint64_t s = 100; s < 124; ++s) {
    const auto w = synth_world(lattice, task.dt_s, s);
    train.push_back(make_train_world(lattice, basis, w.features, w.demos, o));
  }
  RewardNetTrainer trainer(lattice, model, o, std::move(train));
  const auto reports = trainer.train([](const NetEpochReport& r) {
    if (std::getenv("DVPF_VERBOSE") != nullptr)
      std::printf("epoch %d loss %.4f\n", r.epoch, r.mean_loss);
  });
  ASSERT_EQ(static_cast<int>(reports.size()), o.epochs);
  EXPECT_LT(reports.back().mean_loss, reports.front().mean_loss);

  core::ValueIteration vi(lattice, model, o.vi);
  int steps_net = 0, steps_const = 0;
  double right_net = 0.0, right_const = 0.0;
  for (std::uint64_t s = 900; s < 906; ++s) {
    const auto w = synth_world(lattice, task.dt_s, s);
    solve_with_network(trainer.net(), w.features, vi, 200);
    const std::vector<float> q(vi.q().begin(), vi.q().end());
    right_net += toward_goal_count(q, lattice, w, &steps_net);
    const std::vector<float> constant(8 * lattice.size(), 0.5F);
    right_const += toward_goal_count(constant, lattice, w, &steps_const);
  }
  const double acc_net = right_net / steps_net, acc_const = right_const / steps_const;
  ::testing::Test::RecordProperty("novel_accuracy_net", std::to_string(acc_net));
  ::testing::Test::RecordProperty("novel_accuracy_constant", std::to_string(acc_const));
  EXPECT_GT(acc_net, 0.75) << "constant reward: " << acc_const;
  EXPECT_GT(acc_net, acc_const + 0.3);
}

// Tests that the network trained with the paper's gradient (V held fixed) generalises to novel
// worlds (learns_goal_directed_reward).
TEST(NetTrainerTest, LearnsGoalDirectedRewardThatGeneralisesToNovelWorlds) {
  learns_goal_directed_reward(NetTrainOptions::Gradient::kValueHeldFixed, 40);
}

// Tests the same with the fixed-point gradient (one update per world per epoch).
TEST(NetTrainerTest, FixedPointGradientLearnsGoalDirectedRewardThatGeneralises) {
  learns_goal_directed_reward(NetTrainOptions::Gradient::kFixedPoint, 60);
}

}  // namespace
}  // namespace dvpf::reward_net
