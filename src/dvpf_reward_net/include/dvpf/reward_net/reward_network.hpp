// The fully convolutional 3D reward network (LibTorch): lattice features -> R(x, y, z, a).
#pragma once

#include <filesystem>
#include <span>

#include <torch/torch.h>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/reward_net/color_map.hpp"

namespace dvpf::reward_net {

struct RewardNetOptions {
  int in_channels = kFeatureChannels;
  int hidden = 8;
  /// > 0: R = reward_bound * tanh(out / reward_bound), so |R| < reward_bound and V stays
  /// below reward_bound / (1 - gamma) (no unbounded "reward farms"); 0: unbounded.
  double reward_bound = 5.0;
};

/// Three 3x3x3 convolutions with dilations 1, 2, 4 (leaky ReLU, slope 0.1, after each; zero padding
/// keeps the lattice size; receptive field 15 cells) and a 1x1x1 convolution to the 8 actions.
/// Input [B, C, nz, ny, nx], output [B, 8, nz, ny, nx]: R(x, y, z, a) in the lattice layout.
///
/// Shared over yaw: the features are 3D (a third-person cloud has no heading), so the reward of
/// a cell and action is the same in every yaw bin (broadcast_reward); the gradient of the 4D
/// reward is summed over yaw (reduce_reward_gradient). A per-yaw reward would need 8 x nyaw
/// output channels and demonstrations covering every heading.
class RewardNetImpl : public torch::nn::Module {
 public:
  explicit RewardNetImpl(const RewardNetOptions& options = {});
  torch::Tensor forward(const torch::Tensor& features);
  const RewardNetOptions& options() const { return options_; }

 private:
  RewardNetOptions options_;
  torch::nn::Conv3d c1_{nullptr}, c2_{nullptr}, c3_{nullptr}, out_{nullptr};
};
TORCH_MODULE(RewardNet);

/// The feature grid as a [1, C, nz, ny, nx] float tensor (a copy).
torch::Tensor features_tensor(const FeatureGrid& grid);

/// r3: [1, 8, nz, ny, nx] (or [8, nz*ny*nx]) contiguous float. Writes the 4D action-major
/// reward R(s, a) = r3(a, x, y, z) for every yaw bin into r4 (8 * lattice.size()).
/// Throws std::invalid_argument on size mismatches.
void broadcast_reward(const torch::Tensor& r3, const core::Lattice& lattice, std::span<float> r4);

/// dL/dR on the 4D lattice (action-major, 8 * lattice.size()) -> dL/dr3 summed over yaw, as a
/// [1, 8, nz, ny, nx] tensor: the adjoint of broadcast_reward.
torch::Tensor reduce_reward_gradient(std::span<const double> grad4, const core::Lattice& lattice);

/// Saves / loads the network (torch::serialize archive with its options). Load throws
/// std::runtime_error naming the file.
void save_reward_net(RewardNet& net, const std::filesystem::path& path);
RewardNet load_reward_net(const std::filesystem::path& path);

}  // namespace dvpf::reward_net
