// Tests of the reward network's shapes, the yaw broadcast and its adjoint, and save/load.
#include <filesystem>
#include <random>

#include <unistd.h>

#include <gtest/gtest.h>

#include "dvpf/reward_net/reward_network.hpp"
#include "dvpf/testing/temp_dir.hpp"
#include "test_features.hpp"

namespace dvpf::reward_net {
namespace {

const core::LatticeSpec kTiny{{0.0, 1.0, 5}, {0.0, 1.0, 4}, {0.0, 1.0, 3}, 3};

// Tests that the network keeps the lattice size and outputs the 8 actions.
TEST(RewardNetworkTest, OutputShape) {
  torch::set_num_threads(2);
  const core::Lattice lattice(kTiny);
  RewardNet net;
  const auto r = net->forward(features_tensor(random_features(lattice, 1)));
  EXPECT_EQ(r.sizes(), (std::vector<std::int64_t>{1, 8, 3, 4, 5}));
}

// Tests that reduce_reward_gradient is the adjoint of broadcast_reward and that the reward is
// the same in every yaw bin.
TEST(RewardNetworkTest, BroadcastAndReduceAreAdjoint) {
  const core::Lattice lattice(kTiny);
  const auto r3 = torch::randn({1, 8, 3, 4, 5});
  std::vector<float> r4(8 * lattice.size());
  broadcast_reward(r3, lattice, r4);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> g4(r4.size());
  for (auto& g : g4) g = n(rng);
  double lhs = 0.0;
  for (std::size_t i = 0; i < r4.size(); ++i) lhs += static_cast<double>(r4[i]) * g4[i];
  const double rhs = (r3 * reduce_reward_gradient(g4, lattice)).sum().item<double>();
  EXPECT_NEAR(lhs, rhs, 1e-4 * std::abs(lhs) + 1e-4);
  const std::size_t n3 = 60;
  for (std::size_t s = 0; s < n3; ++s) {
    EXPECT_EQ(r4[3 * lattice.size() + s], r4[3 * lattice.size() + 2 * n3 + s]);
  }
  std::vector<float> wrong(7);
  EXPECT_THROW(broadcast_reward(r3, lattice, wrong), std::invalid_argument);
}

// Tests that a saved network loads with the same options and gives the same reward.
TEST(RewardNetworkTest, SaveLoadRoundTrip) {
  const core::Lattice lattice(kTiny);
  RewardNetOptions o;
  o.hidden = 4;
  RewardNet net(o);
  const auto x = features_tensor(random_features(lattice, 2));
  const dvpf::testing::TempDir tmp("dvpf_reward_net_test");
  const auto path = tmp / "net.pt";
  save_reward_net(net, path);
  auto back = load_reward_net(path);
  EXPECT_EQ(back->options().hidden, 4);
  EXPECT_TRUE(torch::allclose(net->forward(x), back->forward(x)));
  EXPECT_THROW(load_reward_net("/nonexistent/dvpf_net.pt"), std::runtime_error);
}

}  // namespace
}  // namespace dvpf::reward_net
