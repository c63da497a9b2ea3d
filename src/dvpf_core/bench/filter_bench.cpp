// Benchmarks of one belief step (predict + correct) on a 32x32x16x16 lattice (262,144 cells).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "dvpf/core/belief_filter.hpp"

namespace dvpf::core {
namespace {

LatticeSpec bench_spec() {
  LatticeSpec s;
  s.x = {-2.5, 2.5, 32};
  s.y = {-2.5, 2.5, 32};
  s.z = {0.0, 2.0, 16};
  s.yaw_bins = 16;
  return s;
}

// A circle through the lattice at about 0.6 cells per step, yaw tangent.
State4 circle_state(int step) {
  const double th = 0.04 * step;
  return {1.5 * std::cos(th), 1.5 * std::sin(th), 0.8, wrap_angle(th + kPi / 2)};
}

Kernel bench_kernel(const Lattice& l, int step) {
  const TransitionModel m = TransitionModel::random(5, 1.0);
  const ActionBasis basis(ActionScale::from_lattice(l, 0.0625));
  const Velocity4 v = Lattice::difference(circle_state(step), circle_state(step + 1)) / 0.0625;
  return m.blend(basis.beta(v));
}

void BM_BeliefStepDense(benchmark::State& state) {
  const Lattice l(bench_spec());
  const ObservationModel obs = ObservationModel::from_lattice(l, 0.35);
  std::vector<double> b(l.size(), 0.0), pred(l.size(), 0.0);
  SparseBelief::from_memberships(l.memberships(circle_state(0))).to_dense(b);
  const Kernel k = bench_kernel(l, 0);
  int step = 0;
  for (auto _ : state) {
    predict_dense(l, k, b, pred);
    correct_dense(l, obs, circle_state(++step), pred);
    b.swap(pred);
    benchmark::DoNotOptimize(b.data());
  }
  state.counters["cells"] = static_cast<double>(l.size());
}
BENCHMARK(BM_BeliefStepDense)->Unit(benchmark::kMicrosecond);

void BM_BeliefStepSparse(benchmark::State& state) {
  const Lattice l(bench_spec());
  BeliefFilter::Options opt;
  opt.observation = ObservationModel::from_lattice(l, 0.35);
  opt.prune_threshold = 1e-10;
  BeliefFilter filter(l, opt);
  filter.reset(circle_state(0));
  std::vector<Kernel> kernels;
  for (int i = 0; i < 64; ++i) kernels.push_back(bench_kernel(l, i));
  int step = 0;
  double support = 0.0;
  for (auto _ : state) {
    filter.predict(kernels[static_cast<std::size_t>(step % 64)]);
    filter.correct(circle_state(++step));
    support += static_cast<double>(filter.belief().size());
  }
  state.counters["support"] = support / static_cast<double>(state.iterations());
}
BENCHMARK(BM_BeliefStepSparse)->Unit(benchmark::kMicrosecond);

void BM_PredictDense(benchmark::State& state) {
  const Lattice l(bench_spec());
  std::vector<double> b(l.size(), 1.0 / static_cast<double>(l.size())), pred(l.size(), 0.0);
  const Kernel k = bench_kernel(l, 0);
  for (auto _ : state) {
    predict_dense(l, k, b, pred);
    benchmark::DoNotOptimize(pred.data());
  }
}
BENCHMARK(BM_PredictDense)->Unit(benchmark::kMicrosecond);

// The same prediction on a DensePredictor's workers. Arg: threads.
void BM_PredictDenseThreads(benchmark::State& state) {
  const Lattice l(bench_spec());
  std::vector<double> b(l.size(), 1.0 / static_cast<double>(l.size())), pred(l.size(), 0.0);
  const Kernel k = bench_kernel(l, 0);
  DensePredictor predictor(l, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    predictor.predict(k, b, pred);
    benchmark::DoNotOptimize(pred.data());
  }
}
BENCHMARK(BM_PredictDenseThreads)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace dvpf::core
