// Planning benchmarks: one VI sweep on 32x32x16x16 x 8 actions; one IRL epoch over 15,000 steps.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "dvpf/core/reward_learner.hpp"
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

// Kernels that move one cell along the action's axis with probability 0.5, else stay.
TransitionModel sparse_axis_model() {
  std::array<Kernel, kNumActions> kernels{};
  for (int a = 0; a < kNumActions; ++a) {
    std::array<int, 4> off{0, 0, 0, 0};
    off[static_cast<std::size_t>(action_axis(a))] = action_sign(a);
    kernels[static_cast<std::size_t>(a)][kCentreTap] = 0.5;
    kernels[static_cast<std::size_t>(a)]
           [static_cast<std::size_t>(tap_index(off[0], off[1], off[2], off[3]))] += 0.5;
  }
  return TransitionModel::from_kernels(kernels);
}

// A 15,000-step demonstration: horizontal circles (1.75 m, 1.4 m/s, z 0.75 m, yaw tangent) at
// 16 Hz with a slow vertical wobble.
Demonstration long_circle_demo() {
  Demonstration d;
  d.dt_s = 1.0 / 16.0;
  const double omega = 1.4 / 1.75;
  for (int t = 0; t <= 15000; ++t) {
    const double phase = omega * d.dt_s * t;
    d.state.emplace_back(1.75 * std::cos(phase), 1.75 * std::sin(phase),
                         0.75 + 0.2 * std::sin(0.05 * phase), wrap_angle(phase + kPi / 2.0));
  }
  for (std::size_t t = 0; t + 1 < d.state.size(); ++t) d.action.push_back(d.executed_velocity(t));
  return d;
}

// One IRL epoch (Algorithm 1: 15,000 QMDP steps, one VI sweep per 128-step trajectory, 118
// sweeps) on 32x32x16x16 with 2 threads. Arg: 0 sparse axis kernels, 1 dense kernels.
void BM_RewardLearnerEpoch(benchmark::State& state) {
  const Lattice lattice(bench_spec());
  const ActionBasis basis(ActionScale::from_lattice(lattice, 1.0 / 16.0));
  const TransitionModel model =
      state.range(0) == 0 ? sparse_axis_model() : TransitionModel::random(1, 0.5);
  RewardTrainOptions options;
  options.chunk_steps = 128;
  options.vi.threads = 2;
  RewardLearner learner(lattice, model, basis, options);
  const std::vector<Demonstration> demos{long_circle_demo()};
  learner.add_demonstrations(demos);
  for (auto _ : state) {
    benchmark::DoNotOptimize(learner.train_epoch().mean_loss);
  }
  state.counters["steps"] = static_cast<double>(learner.num_samples());
  state.counters["sweeps"] = static_cast<double>(learner.num_chunks());
}
BENCHMARK(BM_RewardLearnerEpoch)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// One fixed-point epoch (the exact gradient: 10 forward sweeps, 10 adjoint iterations, the
// soft backup, one full-batch update) on the same lattice and demonstration, 2 threads, beside
// the held-fixed epoch above. Arg: 0 sparse axis kernels, 1 dense kernels.
void BM_RewardLearnerEpochFixedPoint(benchmark::State& state) {
  const Lattice lattice(bench_spec());
  const ActionBasis basis(ActionScale::from_lattice(lattice, 1.0 / 16.0));
  const TransitionModel model =
      state.range(0) == 0 ? sparse_axis_model() : TransitionModel::random(1, 0.5);
  RewardTrainOptions options;
  options.gradient = RewardTrainOptions::Gradient::kFixedPoint;
  options.vi.soft_temperature = 1.0;
  options.vi.threads = 2;
  RewardLearner learner(lattice, model, basis, options);
  const std::vector<Demonstration> demos{long_circle_demo()};
  learner.add_demonstrations(demos);
  for (auto _ : state) {
    benchmark::DoNotOptimize(learner.train_epoch().mean_loss);
  }
  state.counters["steps"] = static_cast<double>(learner.num_samples());
}
BENCHMARK(BM_RewardLearnerEpochFixedPoint)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// One adjoint iteration of value iteration (the backward pass) beside one sweep (above).
void BM_ValueIterationAdjoint(benchmark::State& state) {
  const Lattice lattice(bench_spec());
  ValueIterationOptions options;
  options.threads = static_cast<int>(state.range(0));
  ValueIteration vi(lattice, TransitionModel::random(1, 0.5), options);
  std::vector<float> w(kNumActions * lattice.size(), 0.25f), out(lattice.size());
  for (auto _ : state) {
    vi.adjoint(w, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_ValueIterationAdjoint)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
