// Forward and forward+backward of the reward network on the default lattice (34 x 34 x 14,
// 5 feature channels), LibTorch on 2 threads.
#include <benchmark/benchmark.h>

#include "dvpf/reward_net/goal_task.hpp"
#include "dvpf/reward_net/reward_network.hpp"

namespace {

using dvpf::reward_net::RewardNet;
using dvpf::reward_net::RewardNetOptions;

torch::Tensor input() {
  const dvpf::core::Lattice lattice(dvpf::reward_net::GoalTaskOptions{}.lattice);
  return torch::rand(
      {1, dvpf::reward_net::kFeatureChannels, lattice.nz(), lattice.ny(), lattice.nx()});
}

void BM_Forward(benchmark::State& state) {
  torch::set_num_threads(2);
  torch::manual_seed(1);
  RewardNetOptions o;
  o.hidden = static_cast<int>(state.range(0));
  RewardNet net(o);
  const auto x = input();
  torch::NoGradGuard ng;
  for (auto _ : state) benchmark::DoNotOptimize(net->forward(x).sum().item<float>());
}
BENCHMARK(BM_Forward)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);

void BM_ForwardBackward(benchmark::State& state) {
  torch::set_num_threads(2);
  torch::manual_seed(1);
  RewardNetOptions o;
  o.hidden = static_cast<int>(state.range(0));
  RewardNet net(o);
  const auto x = input();
  const auto g = torch::randn({1, 8, x.size(2), x.size(3), x.size(4)});
  for (auto _ : state) {
    net->zero_grad();
    const auto r = net->forward(x);
    r.backward(g);
    benchmark::DoNotOptimize(net->parameters()[0].grad().data_ptr<float>());
  }
}
BENCHMARK(BM_ForwardBackward)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
