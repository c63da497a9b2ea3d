// BP-RCNN forward pass: the multi-action Bayes filter (prediction by one convolution with the
// blended kernel, correction by a 4D Gaussian observation model).
#pragma once

#include <array>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "dvpf/core/belief.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/core/transition_model.hpp"

namespace dvpf::core {

/// p(s | o) = N(s; o, covariance) over (x_m, y_m, z_m, yaw_rad), yaw difference wrapped.
struct ObservationModel {
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity() * 0.01;
  /// Observations farther than gate_sigma (Mahalanobis) from every predicted cell with mass
  /// re-initialise the belief from the observation's memberships.
  double gate_sigma = 5.0;

  /// Diagonal covariance with standard deviation cell_fraction * cell size on every axis.
  static ObservationModel from_lattice(const Lattice& lattice, double cell_fraction = 0.5);
  /// Throws std::invalid_argument unless covariance is finite, symmetric and positive
  /// definite and gate_sigma > 0.
  void validate() const;
};

/// Prediction b' = K * b (push form, fold at x/y/z edges, wrap in yaw) on dense arrays of
/// lattice size. O(N * 81), vectorised along x, on the calling thread; allocates nothing.
/// `out` must not overlap `in` (std::invalid_argument, as for a size other than the lattice's).
/// Mass is conserved exactly (up to rounding). The result is bit-identical to
/// DensePredictor::predict with any number of threads.
void predict_dense(const Lattice& lattice, const Kernel& kernel, std::span<const double> in,
                   std::span<double> out);

/// predict_dense on `threads` persistent workers (the calling thread is one of them, the
/// others are started in the constructor): the workers take the lattice's (y, z, yaw) rows in
/// blocks of 32 from a shared counter. The result is bit-identical for every thread count (each
/// cell is computed by one thread in a fixed order). predict() allocates nothing. Not thread-safe:
/// one caller at a time. Movable, not copyable.
class DensePredictor {
 public:
  /// Throws std::invalid_argument when threads < 1.
  explicit DensePredictor(const Lattice& lattice, int threads = 2);
  ~DensePredictor();
  DensePredictor(DensePredictor&&) noexcept;
  DensePredictor& operator=(DensePredictor&&) noexcept;
  DensePredictor(const DensePredictor&) = delete;
  DensePredictor& operator=(const DensePredictor&) = delete;

  const Lattice& lattice() const;
  int threads() const;

  /// out = K * in as predict_dense (same checks, same result).
  void predict(const Kernel& kernel, std::span<const double> in, std::span<double> out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Result of a correction step.
struct CorrectionResult {
  bool reinitialised = false;    ///< the observation fell outside the gate of the prediction
  double min_mahalanobis = 0.0;  ///< distance of the closest predicted cell with mass
};

/// Correction b = eta O(o) . b' in place on a dense array. Computed in the log domain (no
/// underflow); re-initialises from memberships(o) when the observation is outside the gate.
/// Throws std::invalid_argument on a non-finite observation.
CorrectionResult correct_dense(const Lattice& lattice, const ObservationModel& model,
                               const State4& observation, std::span<double> belief);

/// The filter on the sparse support. Holds preallocated scratch of lattice size, so a step
/// allocates nothing once the support vectors have grown to their working size.
///
/// After each correction cells with p <= prune_threshold are dropped and the rest
/// renormalised; with the default threshold it matches the dense path within 1e-6.
class BeliefFilter {
 public:
  struct Options {
    ObservationModel observation;
    double prune_threshold = 1e-12;
  };

  /// Throws std::invalid_argument on a bad observation model or a negative threshold.
  BeliefFilter(const Lattice& lattice, const Options& options);

  const Lattice& lattice() const { return lattice_; }
  const Options& options() const { return options_; }

  /// Belief := memberships(state).
  void reset(const State4& state);
  /// Belief := b (validated: indices in range, probabilities finite, positive, mass 1 +- 1e-6).
  void reset(const SparseBelief& belief);

  /// Prediction with the blended kernel of the action mix (one convolution).
  void predict(const Kernel& blended_kernel);
  /// Correction with an observation; see correct_dense.
  CorrectionResult correct(const State4& observation);

  /// The current belief. Indices are sorted after reset() and correct(); after predict() they
  /// are in scatter order (unsorted) until the next correction.
  const SparseBelief& belief() const { return belief_; }
  State4 mean() const { return mean_state(lattice_, belief_); }

 private:
  void gather_from_scratch();

  Lattice lattice_;
  Options options_;
  Eigen::Matrix4d precision_;
  SparseBelief belief_;
  std::vector<double> scratch_;        // dense, lattice size, all zero between steps
  std::vector<std::uint8_t> touched_;  // dense flags, all zero between steps
  std::vector<std::uint32_t> touched_list_;
  std::vector<double> log_lik_;
  std::array<std::vector<double>, 4> axis_delta_;
};

/// Sparse prediction into a dense scratch array (zero on entry outside `touched`): adds
/// K * b into scratch and appends every newly touched cell to `touched` (flagged in `flags`).
/// Used by the filter and the transition learner.
void predict_sparse_into(const Lattice& lattice, const Kernel& kernel, const SparseBelief& in,
                         std::span<double> scratch, std::span<std::uint8_t> flags,
                         std::vector<std::uint32_t>& touched);

}  // namespace dvpf::core
