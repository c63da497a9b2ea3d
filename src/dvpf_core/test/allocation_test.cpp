// Proves that the per-step hot paths allocate nothing once warmed up: the sparse filter step,
// the belief tracker's pose handling and a value-iteration sweep. Global operator new is
// replaced for this test binary by a counting one (it forwards to malloc).
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "dvpf/core/belief_filter.hpp"
#include "dvpf/core/belief_tracker.hpp"
#include "dvpf/core/value_iteration.hpp"
#include "test_util.hpp"

namespace {
std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* counted_aligned_alloc(std::size_t n, std::align_val_t a) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const auto al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_aligned_alloc(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_aligned_alloc(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace dvpf::core {
namespace {

using testing::axis_kernels;
using testing::test_spec;

State4 circle(int step) {
  const double th = 0.05 * step;
  return {0.9 + 0.5 * std::cos(th), 0.9 + 0.5 * std::sin(th), 0.4, wrap_angle(th + kPi / 2)};
}

// Tests that a sparse predict + correct step allocates nothing after warm-up.
TEST(Allocation, SparseFilterStepAllocatesNothing) {
  const Lattice l(test_spec(20, 20, 8, 16));
  BeliefFilter::Options opt;
  opt.observation = ObservationModel::from_lattice(l, 0.35);
  BeliefFilter filter(l, opt);
  const TransitionModel m = axis_kernels(0.6, 0.1);
  const ActionBasis basis(ActionScale::from_lattice(l, 0.1));
  filter.reset(circle(0));
  const auto step = [&](int k) {
    filter.predict(m.blend(basis.beta(Lattice::difference(circle(k), circle(k + 1)) / 0.1)));
    filter.correct(circle(k + 1));
  };
  for (int k = 0; k < 50; ++k) step(k);  // support vectors reach their working size
  const long before = g_allocations.load();
  for (int k = 50; k < 250; ++k) step(k);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_NEAR(filter.belief().mass(), 1.0, 1e-9);
}

// Tests that the belief tracker's command and pose handling allocates nothing after warm-up.
TEST(Allocation, BeliefTrackerPoseAllocatesNothing) {
  DynamicsModel model;
  model.lattice = test_spec(20, 20, 8, 16);
  model.dt_s = 0.1;
  model.scale = ActionScale::from_lattice(Lattice(model.lattice), model.dt_s);
  model.transition = axis_kernels(0.6, 0.1);
  BeliefTracker tracker(model, {});
  constexpr std::int64_t kStepNs = 10'000'000;  // 100 Hz poses
  // The vehicle flies circle() with one step per 0.1 s and is commanded its own velocity.
  const auto feed = [&](int k, const State4& offset) {
    const double u = k / 10.0;
    const int i = static_cast<int>(u);
    const State4 a = circle(i), b = circle(i + 1);
    const State4 s = a + (u - i) * Lattice::difference(a, b) + offset;
    tracker.on_command(k * kStepNs, Lattice::difference(a, b) / 0.1);
    tracker.on_pose(k * kStepNs, s);
  };
  for (int k = 0; k < 500; ++k) feed(k, State4::Zero());
  long before = g_allocations.load();
  for (int k = 500; k < 2500; ++k) feed(k, State4::Zero());
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(tracker.counters().reinitialisations, 0u);
  // A jump of the observation (re-initialisation from its memberships) allocates nothing either.
  before = g_allocations.load();
  for (int k = 2500; k < 2600; ++k) feed(k, State4(0.4, 0.0, 0.0, 0.0));
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GE(tracker.counters().reinitialisations, 1u);
}

// Tests that a dense prediction on two worker threads allocates nothing.
TEST(Allocation, DensePredictionAllocatesNothing) {
  const Lattice l(test_spec(20, 20, 8, 16));
  DensePredictor predictor(l, 2);
  const Kernel k = axis_kernels(0.6, 0.1).kernel(0);
  std::vector<double> b(l.size(), 1.0 / static_cast<double>(l.size())), out(l.size(), 0.0);
  predictor.predict(k, b, out);
  predict_dense(l, k, out, b);
  const long before = g_allocations.load();
  for (int i = 0; i < 10; ++i) {
    predictor.predict(k, b, out);
    predict_dense(l, k, out, b);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

// Tests that a value-iteration sweep (two worker threads) allocates nothing.
TEST(Allocation, ValueIterationSweepAllocatesNothing) {
  const Lattice l(test_spec(16, 16, 8, 8));
  ValueIterationOptions opt;
  opt.threads = 2;
  ValueIteration vi(l, axis_kernels(0.6, 0.1), opt);
  vi.add_reward(l.index({8, 8, 4, 4}), 0, 1.0f);
  vi.sweep();
  const long before = g_allocations.load();
  for (int i = 0; i < 20; ++i) vi.sweep();
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace dvpf::core
