// Simulated motion-capture system: noisy pose samples at a fixed rate, with dropouts.
#pragma once

#include <cstdint>
#include <optional>
#include <random>

#include <Eigen/Core>

#include "dvpf/sim/quadrotor_model.hpp"

namespace dvpf::sim {

struct MocapParams {
  double rate_hz = 100.0;
  /// Standard deviation of the position noise per axis (sub-millimetre like a real system).
  double position_noise_std_m = 0.0003;
  double yaw_noise_std_rad = 0.002;
  /// Probability that a dropout starts at a given sample, and its mean length in samples
  /// (geometric). A dropped sample is simply not delivered.
  double dropout_probability = 0.005;
  double dropout_mean_length_samples = 3.0;

  /// Throws SimError naming the field when a value is invalid.
  void validate() const;
};

/// One delivered pose sample. `sequence` counts every sample slot, dropped or not, so gaps in
/// it reveal dropouts.
struct MocapSample {
  std::int64_t t_ns = 0;
  std::uint64_t sequence = 0;
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  Eigen::Vector4d q_WB_wxyz{1.0, 0.0, 0.0, 0.0};
};

/// Produces samples at multiples of the sample period. Deterministic for a seed.
class MocapSensor {
 public:
  MocapSensor(const MocapParams& params, std::uint64_t seed);

  /// Time of the next sample slot.
  std::int64_t next_sample_ns() const { return next_ns_; }
  /// Called by the simulator once the simulation time reaches next_sample_ns(): observes the
  /// true state, advances to the next slot and returns the sample unless it was dropped.
  std::optional<MocapSample> sample(const RigidBodyState& truth);

  const MocapParams& params() const { return params_; }

 private:
  MocapParams params_;
  std::mt19937_64 rng_;
  std::int64_t period_ns_;
  std::int64_t next_ns_ = 0;
  std::uint64_t sequence_ = 0;
  int dropout_left_ = 0;
};

}  // namespace dvpf::sim
