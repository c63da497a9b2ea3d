// The LibTorch peers of dvpf_core's kernels: the same computation written the way a PyTorch
// user would (convolutions, rolls, index_add_), for the side-by-side benchmark. Each peer is
// checked against the dvpf_core result in test/torch_peers_test.cpp and by `dvpf_bench`
// before it is timed.
//
// Dense tensors use the lattice layout as a 4D tensor [nyaw, nz, ny, nx] (x innermost, as
// dvpf_core's flat arrays), so a lattice-sized std::vector is a from_blob view.
#pragma once

#include <span>

#include <torch/torch.h>

#include "dvpf/core/belief.hpp"
#include "dvpf/core/belief_filter.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/core/transition_model.hpp"

namespace dvpf::bench {

/// A lattice-sized span as a [nyaw, nz, ny, nx] tensor view (no copy; the span must outlive it).
torch::Tensor lattice_view(const core::Lattice& lattice, std::span<double> values);
torch::Tensor lattice_view(const core::Lattice& lattice, std::span<float> values);

/// predict_dense: b' = K * b in push form (conv_transpose3d over (z, y, x) with the yaw
/// slices as the batch and the three dyaw slices of K as output channels, the one-cell border
/// folded back onto the edges, rolled and summed over dyaw). `b` is [nyaw, nz, ny, nx] of
/// dtype float64 or float32 (the kernel is cast to it).
torch::Tensor predict_dense(const core::Kernel& kernel, const torch::Tensor& b);

/// correct_dense on a [nyaw, nz, ny, nx] float64 belief (in place); the same gate, likelihood
/// flush and 1e-200 flush. Returns false (belief untouched) when the observation is outside
/// the gate (the dvpf_core function re-initialises then; the bench never gets there).
bool correct_dense(const core::Lattice& lattice, const core::ObservationModel& model,
                   const core::State4& observation, torch::Tensor& b);

/// One synchronous value-iteration sweep in float32:
///   Q_a = R_a + sum_k w_a(k) V(clamp(s + offset_k))   (w_a = gamma * T_a, as float)
///   V' = max_a Q_a,
/// as one conv3d with 8 x 3 output channels (action, dyaw) on the replicate-padded V with the
/// yaw slices as the batch, rolled and summed over dyaw. `weights` holds gamma * T_a(k) for
/// the kernels the dvpf_core sweep uses (ValueIteration::effective_kernel).
class VISweep {
 public:
  VISweep(const core::Lattice& lattice, const std::array<core::Kernel, core::kNumActions>& kernels,
          double gamma);
  /// r: [8, nyaw, nz, ny, nx] float32; v: [nyaw, nz, ny, nx] float32, replaced by V'.
  /// Returns max |V' - V|; q (if defined) receives Q [8, nyaw, nz, ny, nx].
  double sweep(const torch::Tensor& r, torch::Tensor& v, torch::Tensor* q = nullptr);

 private:
  torch::Tensor weight_;  // [24, 1, 3, 3, 3]
};

/// BeliefFilter::predict + correct on the sparse support: neighbour indices of every support
/// cell and tap (fold, wrap), index_add_ into a persistent dense scratch, the touched cells
/// gathered with nonzero(), Mahalanobis over the support, the same likelihood ratio, pruning
/// (p > prune_threshold) and renormalisation. The belief stays sorted by index.
class SparseFilter {
 public:
  SparseFilter(const core::Lattice& lattice, const core::BeliefFilter::Options& options);
  void reset(const core::SparseBelief& belief);
  void predict(const core::Kernel& kernel);
  /// Returns false (belief untouched) outside the gate.
  bool correct(const core::State4& observation);
  /// The current belief (indices ascending).
  core::SparseBelief belief() const;

 private:
  core::Lattice lattice_;
  core::BeliefFilter::Options options_;
  torch::Tensor precision_;  // [4, 4] float64
  torch::Tensor offsets_;    // [81, 4] int64 (dx, dy, dz, dyaw)
  torch::Tensor scratch_;    // [N] float64, zero between steps
  torch::Tensor index_;      // [S] int64
  torch::Tensor prob_;       // [S] float64
};

}  // namespace dvpf::bench
