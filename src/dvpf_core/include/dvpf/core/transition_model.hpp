// Learned transition dynamics: one 3x3x3x3 kernel per basis action, circular in yaw.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/lattice.hpp"

namespace dvpf::core {

/// Taps of a 3x3x3x3 kernel. Tap k holds the offset (dx, dy, dz, dyaw) in cells, each in
/// {-1, 0, 1}, with k = ((dyaw + 1) * 3 + (dz + 1)) * 9 + (dy + 1) * 3 + (dx + 1) (x fastest,
/// the same order as the lattice layout). Tap 40 is the zero offset.
inline constexpr int kKernelTaps = 81;
inline constexpr int kCentreTap = 40;

/// A kernel over the 81 taps; as a transition kernel it is nonnegative and sums to 1.
using Kernel = std::array<double, kKernelTaps>;

/// The offset of tap k in cells, (dx, dy, dz, dyaw).
inline constexpr std::array<int, 4> tap_offset(int k) {
  return {k % 3 - 1, (k / 3) % 3 - 1, (k / 9) % 3 - 1, k / 27 - 1};
}
/// The tap of an offset, each component in {-1, 0, 1}.
inline constexpr int tap_index(int dx, int dy, int dz, int dyaw) {
  return ((dyaw + 1) * 3 + (dz + 1)) * 9 + (dy + 1) * 3 + (dx + 1);
}

/// Eight transition kernels T_j, parametrised by unconstrained logits: T_j = softmax(logits_j).
/// So every kernel is nonnegative and sums to 1 by construction.
///
/// Semantics (push form): executing basis action j from cell s moves probability T_j(k) to cell
/// s + offset(k). In yaw the offset wraps around the circle; in x, y, z a target outside the
/// lattice is folded back onto the edge cell, so probability mass is conserved.
class TransitionModel {
 public:
  /// All kernels equal to the identity-free uniform kernel (all logits zero).
  TransitionModel();

  /// Seeded random logits ~ N(0, stddev^2).
  static TransitionModel random(std::uint64_t seed, double stddev = 0.5);
  /// Kernels from probabilities. Throws std::invalid_argument when a kernel has a negative or
  /// non-finite tap or does not sum to 1 within 1e-6. Zero taps get logit log(1e-30).
  static TransitionModel from_kernels(const std::array<Kernel, kNumActions>& kernels);
  /// Throws std::invalid_argument on a non-finite logit.
  static TransitionModel from_logits(const std::array<Kernel, kNumActions>& logits);

  const Kernel& kernel(int action) const { return kernels_[static_cast<std::size_t>(action)]; }
  const Kernel& logits(int action) const { return logits_[static_cast<std::size_t>(action)]; }
  const std::array<Kernel, kNumActions>& kernels() const { return kernels_; }
  const std::array<Kernel, kNumActions>& all_logits() const { return logits_; }

  /// Replaces the logits of one action and recomputes its kernel.
  void set_logits(int action, const Kernel& logits);

  /// The blended kernel sum_j beta_j T_j (nonnegative, sums to 1 when beta does).
  Kernel blend(const Beta& beta) const;
  /// Expected offset in cells (dx, dy, dz, dyaw) of kernel T_j, ignoring the boundary fold.
  Eigen::Vector4d expected_offset_cells(int action) const;
  /// Expected offset in cells of the blended kernel for beta.
  Eigen::Vector4d expected_offset_cells(const Beta& beta) const;

  /// Backpropagates dL/dT_j(k) (for every j, k) to dL/dlogits_j(k) through the softmax.
  void kernel_grad_to_logit_grad(const std::array<Kernel, kNumActions>& dkernel,
                                 std::array<Kernel, kNumActions>& dlogits) const;

 private:
  void refresh(int action);

  std::array<Kernel, kNumActions> logits_{};
  std::array<Kernel, kNumActions> kernels_{};
};

/// The expected offset of kernel k in cells (dx, dy, dz, dyaw), ignoring the boundary fold.
Eigen::Vector4d expected_offset_cells(const Kernel& kernel);

}  // namespace dvpf::core

namespace dvpf::core {

/// Everything needed to use a learned transition model: the lattice it lives on, the filter
/// step it was learned for, the action scaling and the kernels. This is what model files hold.
struct DynamicsModel {
  LatticeSpec lattice;
  double dt_s = 0.0625;
  ActionScale scale;
  TransitionModel transition;
  /// The kernels are speed scaled (core::speed_scaled_kernel in transition_learner.hpp): the
  /// prediction for an action of speed fraction sigma is sigma * blend + (1 - sigma) *
  /// identity. False: the paper's model, blend(beta) whatever the speed.
  bool speed_scaled = false;
};

}  // namespace dvpf::core
