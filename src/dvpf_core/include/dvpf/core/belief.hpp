// Beliefs over the lattice: sparse (support + probabilities) and dense arrays.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "dvpf/core/lattice.hpp"

namespace dvpf::core {

/// A belief stored on its support: cells with probability above a threshold.
/// Invariants: index sorted ascending and unique, prob[i] > 0, sum(prob) == 1 within 1e-9.
/// Probabilities are double: the mass invariant (1e-9) is below float32 resolution.
struct SparseBelief {
  std::vector<std::uint32_t> index;
  std::vector<double> prob;

  std::size_t size() const { return index.size(); }
  void clear() {
    index.clear();
    prob.clear();
  }
  double mass() const;
  /// The belief of a continuous state: its multilinear memberships (16 corners, merged).
  static SparseBelief from_memberships(const Memberships& m);
  /// The same in place, reusing this belief's storage (no allocation once it holds 16 cells).
  void assign_memberships(const Memberships& m);
  /// Dense -> sparse, keeping cells with p > threshold (no renormalisation).
  static SparseBelief from_dense(std::span<const double> dense, double threshold = 0.0);
  /// Writes this belief into a dense array of lattice size (zeroing it first).
  void to_dense(std::span<double> dense) const;
};

/// The mean state of a belief: probability-weighted x, y, z and the circular mean of yaw.
State4 mean_state(const Lattice& lattice, const SparseBelief& belief);
State4 mean_state(const Lattice& lattice, std::span<const double> dense);

}  // namespace dvpf::core
