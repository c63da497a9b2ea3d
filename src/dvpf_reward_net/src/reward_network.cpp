#include "dvpf/reward_net/reward_network.hpp"

#include <stdexcept>
#include <string>

namespace dvpf::reward_net {

namespace {
torch::nn::Conv3dOptions conv(int in, int out, int k, int dilation) {
  return torch::nn::Conv3dOptions(in, out, k).padding(dilation * (k / 2)).dilation(dilation);
}
}  // namespace

RewardNetImpl::RewardNetImpl(const RewardNetOptions& options) : options_(options) {
  if (options_.in_channels < 1 || options_.hidden < 1 || !(options_.reward_bound >= 0.0)) {
    throw std::invalid_argument(
        "RewardNetOptions: in_channels and hidden must be >= 1, reward_bound >= 0");
  }
  c1_ = register_module("c1", torch::nn::Conv3d(conv(options_.in_channels, options_.hidden, 3, 1)));
  c2_ = register_module("c2", torch::nn::Conv3d(conv(options_.hidden, options_.hidden, 3, 2)));
  c3_ = register_module("c3", torch::nn::Conv3d(conv(options_.hidden, options_.hidden, 3, 4)));
  out_ = register_module("out", torch::nn::Conv3d(conv(options_.hidden, core::kNumActions, 1, 1)));
}

torch::Tensor RewardNetImpl::forward(const torch::Tensor& features) {
  const auto act = torch::nn::functional::LeakyReLUFuncOptions().negative_slope(0.1);
  auto h = torch::nn::functional::leaky_relu(c1_->forward(features), act);
  h = torch::nn::functional::leaky_relu(c2_->forward(h), act);
  h = torch::nn::functional::leaky_relu(c3_->forward(h), act);
  auto r = out_->forward(h);
  if (options_.reward_bound > 0.0) {
    r = options_.reward_bound * torch::tanh(r / options_.reward_bound);
  }
  return r;
}

torch::Tensor features_tensor(const FeatureGrid& grid) {
  const auto c = static_cast<std::int64_t>(grid.data.size() / grid.cells());
  return torch::from_blob(const_cast<float*>(grid.data.data()), {1, c, grid.nz, grid.ny, grid.nx},
                          torch::kFloat32)
      .clone();
}

void broadcast_reward(const torch::Tensor& r3, const core::Lattice& lattice, std::span<float> r4) {
  const std::size_t n3 = static_cast<std::size_t>(lattice.nx()) *
                         static_cast<std::size_t>(lattice.ny()) *
                         static_cast<std::size_t>(lattice.nz());
  const std::size_t n = lattice.size();
  const auto flat = r3.detach().to(torch::kFloat32).contiguous();
  if (static_cast<std::size_t>(flat.numel()) != core::kNumActions * n3 ||
      r4.size() != core::kNumActions * n) {
    throw std::invalid_argument("broadcast_reward: sizes do not match the lattice (" +
                                std::to_string(flat.numel()) + " reward values, " +
                                std::to_string(r4.size()) + " lattice entries)");
  }
  const float* src = flat.data_ptr<float>();
  for (int a = 0; a < core::kNumActions; ++a) {
    for (int yaw = 0; yaw < lattice.nyaw(); ++yaw) {
      float* dst = r4.data() + static_cast<std::size_t>(a) * n + static_cast<std::size_t>(yaw) * n3;
      std::copy_n(src + static_cast<std::size_t>(a) * n3, n3, dst);
    }
  }
}

torch::Tensor reduce_reward_gradient(std::span<const double> grad4, const core::Lattice& lattice) {
  const std::size_t n3 = static_cast<std::size_t>(lattice.nx()) *
                         static_cast<std::size_t>(lattice.ny()) *
                         static_cast<std::size_t>(lattice.nz());
  const std::size_t n = lattice.size();
  if (grad4.size() != core::kNumActions * n) {
    throw std::invalid_argument("reduce_reward_gradient: " + std::to_string(grad4.size()) +
                                " values for a lattice of " + std::to_string(n) + " cells");
  }
  auto g = torch::zeros({1, core::kNumActions, lattice.nz(), lattice.ny(), lattice.nx()},
                        torch::kFloat32);
  float* dst = g.data_ptr<float>();
  for (int a = 0; a < core::kNumActions; ++a) {
    for (int yaw = 0; yaw < lattice.nyaw(); ++yaw) {
      const double* src =
          grad4.data() + static_cast<std::size_t>(a) * n + static_cast<std::size_t>(yaw) * n3;
      float* d = dst + static_cast<std::size_t>(a) * n3;
      for (std::size_t i = 0; i < n3; ++i) d[i] += static_cast<float>(src[i]);
    }
  }
  return g;
}

void save_reward_net(RewardNet& net, const std::filesystem::path& path) {
  torch::serialize::OutputArchive archive;
  archive.write("dvpf_in_channels", torch::tensor({net->options().in_channels}));
  archive.write("dvpf_hidden", torch::tensor({net->options().hidden}));
  archive.write("dvpf_reward_bound", torch::tensor({net->options().reward_bound}));
  net->save(archive);
  archive.save_to(path.string());
}

RewardNet load_reward_net(const std::filesystem::path& path) {
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(path.string());
    torch::Tensor in, hidden;
    archive.read("dvpf_in_channels", in);
    archive.read("dvpf_hidden", hidden);
    torch::Tensor bound;
    archive.read("dvpf_reward_bound", bound);
    RewardNetOptions o;
    o.in_channels = static_cast<int>(in.item<std::int64_t>());
    o.hidden = static_cast<int>(hidden.item<std::int64_t>());
    o.reward_bound = bound.item<double>();
    RewardNet net(o);
    net->load(archive);
    return net;
  } catch (const c10::Error& e) {
    throw std::runtime_error("cannot load reward network " + path.string() + ": " +
                             e.what_without_backtrace());
  }
}

}  // namespace dvpf::reward_net
