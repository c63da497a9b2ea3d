// VI-RCNN forward pass: value iteration on the 4D lattice with the learned transition kernels.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string_view>

#include "dvpf/core/lattice.hpp"
#include "dvpf/core/transition_model.hpp"

namespace dvpf::core {

/// The instruction-set variant of the sweep's inner kernel. Every variant adds in the same
/// order, so they give the same floats when the build has FMA (the compiler contracts every
/// variant alike); in a build without it (x86-64 v1) only the AVX2 / AVX-512 variants fuse
/// multiply-adds, and results differ in the last bits. They differ in speed only.
enum class SweepKernel {
  kAuto,    ///< the fastest this build and this CPU have (AVX-512, else AVX2, else the build's)
  kBuild,   ///< the build's own (-march, DVPF_MARCH)
  kScalar,  ///< plain scalar loops (the reference)
  kAvx2,    ///< 2 x 8-float vectors (x86-64 CPUs with AVX2)
  kAvx512,  ///< one 16-float vector (x86-64 CPUs with AVX-512F)
};
/// "auto", "build", "scalar", "avx2", "avx512".
std::string_view to_string(SweepKernel kernel);
/// True when this build has `kernel` and this CPU runs it (kAuto, kBuild, kScalar: always).
bool sweep_kernel_available(SweepKernel kernel);

struct ValueIterationOptions {
  /// Discount factor, in [0, 1).
  double gamma = 0.95;
  /// solve() stops once the Bellman residual max_s |V_new(s) - V_old(s)| is <= tolerance.
  double tolerance = 1e-4;
  /// solve() stops after this many sweeps at the latest (>= 1).
  int max_iterations = 500;
  /// Worker threads for a sweep (>= 1; the calling thread is one of them). Results are
  /// bit-identical for every thread count.
  int threads = 2;
  /// Kernel taps with T_a(k) < tap_tolerance (kernels sum to 1, so this is relative to the
  /// kernel mass) are dropped and the remaining taps renormalised to sum 1. 0 keeps every
  /// nonzero tap (exact). Groups of 3 x-taps that are zero for all 8 actions are skipped.
  /// The default 1e-9 is below float32 resolution (6e-8) and removes the 1e-12 taps that
  /// TransitionModel::from_kernels gives zero probabilities, so sparse kernels are fast.
  double tap_tolerance = 1e-9;
  /// 0: the hard backup V(s) = max_a Q(s, a). > 0: the soft (log-sum-exp) backup
  /// V(s) = soft_temperature * log sum_a exp(Q(s, a) / soft_temperature), which is the value
  /// of the softmax policy at that temperature (maximum-entropy RL): with the policy's
  /// temperature the field's softmax is consistent with the values it comes from.
  double soft_temperature = 0.0;
  /// The sweep kernel's variant (benchmarks and tests pick one; a variant this build or CPU
  /// lacks is refused by the constructor).
  SweepKernel kernel = SweepKernel::kAuto;
};

/// Value iteration (the VI-RCNN):
///   Q(s, a) = R(s, a) + gamma * sum_k T_a(k) V(s + offset_k),   V(s) = max_a Q(s, a)
/// (or its log-sum-exp, ValueIterationOptions::soft_temperature),
/// in pull form with the same boundary rule as the filter (Lattice::neighbour: x, y, z clamped
/// onto the lattice, yaw wrapped). Dimensionless reward units; Q and V in the same units.
///
/// Storage is float32. R and Q are 8 lattice-sized arrays, action-major: element (s, a) at
/// a * lattice.size() + s, with the lattice's flat layout (x innermost). V is one lattice array.
///
/// A sweep is synchronous (Jacobi): every Q is computed from the V of the previous sweep, so
/// the result does not depend on the order or the split of the work. The work is split over
/// (yaw, z) slabs between `threads` workers (persistent threads, started in the constructor).
/// A sweep allocates nothing. Cost per sweep: O(N * 8 * active taps), vectorised along x.
///
/// Not thread-safe: one caller at a time. Movable, not copyable.
class ValueIteration {
 public:
  struct SolveResult {
    int iterations = 0;
    double residual = 0.0;  ///< Bellman residual of the last sweep
    bool converged = false;
  };

  /// R, Q and V start at zero. Throws std::invalid_argument on gamma outside [0, 1),
  /// a negative or non-finite tolerance, max_iterations < 1, threads < 1 or
  /// tap_tolerance outside [0, 1/81].
  ValueIteration(const Lattice& lattice, const TransitionModel& model,
                 const ValueIterationOptions& options = {});
  ~ValueIteration();
  ValueIteration(ValueIteration&&) noexcept;
  ValueIteration& operator=(ValueIteration&&) noexcept;
  ValueIteration(const ValueIteration&) = delete;
  ValueIteration& operator=(const ValueIteration&) = delete;

  const Lattice& lattice() const;
  const ValueIterationOptions& options() const;

  /// Replaces the kernels (applying tap_tolerance). Q is not recomputed until the next sweep.
  void set_model(const TransitionModel& model);
  /// The kernel of action a as used by the sweep (after tap dropping and renormalisation).
  const Kernel& effective_kernel(int action) const;
  /// Number of the 27 (dy, dz, dyaw) tap groups the sweep visits.
  int active_tap_groups() const;

  /// R, action-major (8 * N). Writing R does not touch Q until the next sweep (use add_reward).
  std::span<float> reward();
  std::span<const float> reward() const;
  std::span<const float> reward(int action) const;
  /// Q, action-major (8 * N), as of the last sweep plus any add_reward since.
  std::span<const float> q() const;
  std::span<const float> q(int action) const;
  /// V = max_a Q of the last sweep (or the warm start).
  std::span<const float> value() const;

  /// R(cell, action) += delta and Q(cell, action) += delta: the update of R with V held fixed
  /// (Q = R + gamma T V stays exact for the current V). Precondition: cell < N, 0 <= action < 8.
  void add_reward(std::size_t cell, int action, float delta) {
    const std::size_t i = static_cast<std::size_t>(action) * n_ + cell;
    r_[i] += delta;
    q_[i] += delta;
  }

  /// Warm start: V := value (lattice size, finite). Throws std::invalid_argument otherwise.
  void set_value(std::span<const float> value);
  /// Sets R, Q and V to zero.
  void reset();

  /// One Bellman backup of every (s, a): Q = R + gamma T V, then V = max_a Q.
  /// Returns the Bellman residual max_s |V_new(s) - V_old(s)|.
  double sweep();
  /// The adjoint (transpose) of the backup's expectation V -> gamma sum_k T_a(k) V(s + k):
  ///   out(s') = gamma * sum_a sum_{(s, k): neighbour(s, k) = s'} T_a(k) w(s, a),
  /// with the sweep's boundary rule (x, y, z clamped, yaw wrapped) and its effective kernels,
  /// so that <out, V> = gamma * sum_{s, a} w(s, a) (T_a V)(s) for every V. w is action-major
  /// (8 * N), out one lattice array. This is the backward pass of value iteration (the
  /// gradient of a loss on Q with respect to V). Same threads and the same determinism as
  /// sweep(); allocates only on the first call. Throws std::invalid_argument on a size
  /// mismatch.
  void adjoint(std::span<const float> w, std::span<float> out);

  /// Sweeps until the residual is <= options().tolerance or options().max_iterations sweeps.
  SolveResult solve();
  /// As solve() with an explicit cap (>= 1).
  SolveResult solve(int max_iterations);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  // Raw views into impl_ for the inline add_reward.
  float* r_ = nullptr;
  float* q_ = nullptr;
  std::size_t n_ = 0;
};

}  // namespace dvpf::core
