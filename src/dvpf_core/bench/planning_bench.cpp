// Planning benchmarks: one VI sweep on 32x32x16x16 x 8 actions; one IRL epoch over 15,000 steps.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "dvpf/core/value_iteration.hpp"

namespace {

using namespace dvpf::core;

LatticeSpec bench_spec() {
  LatticeSpec spec;
  spec.x = {-2.5, 2.5, 32};
  spec.y = {-2.5, 2.5, 32};
  spec.z = {0.0, 2.0, 16};
  spec.yaw_bins = 16;
  return spec;
}

// One sweep with dense (learned-like, all 81 taps nonzero) kernels. Arg: threads.
void BM_ValueIterationSweepDense(benchmark::State& state) {
  const Lattice lattice(bench_spec());
  ValueIterationOptions options;
  options.threads = static_cast<int>(state.range(0));
  ValueIteration vi(lattice, TransitionModel::random(1, 0.5), options);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (auto& r : vi.reward()) r = u(rng);
  for (auto _ : state) {
    benchmark::DoNotOptimize(vi.sweep());
  }
  state.counters["cells"] = static_cast<double>(lattice.size());
  state.counters["tap_groups"] = vi.active_tap_groups();
}
BENCHMARK(BM_ValueIterationSweepDense)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// One sweep with sparse kernels (each action moves one cell along its axis or stays).
void BM_ValueIterationSweepSparse(benchmark::State& state) {
  const Lattice lattice(bench_spec());
  std::array<Kernel, kNumActions> kernels{};
  for (int a = 0; a < kNumActions; ++a) {
    std::array<int, 4> off{0, 0, 0, 0};
    off[static_cast<std::size_t>(action_axis(a))] = action_sign(a);
    kernels[static_cast<std::size_t>(a)][kCentreTap] = 0.5;
    kernels[static_cast<std::size_t>(a)]
           [static_cast<std::size_t>(tap_index(off[0], off[1], off[2], off[3]))] += 0.5;
  }
  ValueIterationOptions options;
  options.threads = static_cast<int>(state.range(0));
  ValueIteration vi(lattice, TransitionModel::from_kernels(kernels), options);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (auto& r : vi.reward()) r = u(rng);
  for (auto _ : state) {
    benchmark::DoNotOptimize(vi.sweep());
  }
  state.counters["tap_groups"] = vi.active_tap_groups();
}
BENCHMARK(BM_ValueIterationSweepSparse)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
