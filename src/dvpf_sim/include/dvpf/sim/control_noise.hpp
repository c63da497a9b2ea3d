// Seeded control noise added to the executed velocity (the paper's "artificial noise").
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace dvpf::sim {

/// Ornstein-Uhlenbeck noise on the velocity set point: stationary standard deviation
/// `std_mps` per axis (z scaled by `z_scale`), correlation time `time_constant_s`.
/// std_mps = 0 disables it.
struct ControlNoiseParams {
  double std_mps = 0.0;
  double time_constant_s = 0.5;
  double z_scale = 0.5;

  void validate() const;
};

class ControlNoise {
 public:
  ControlNoise(const ControlNoiseParams& params, std::uint64_t seed);
  /// Advances by dt_s (> 0) and returns the new noise value [m/s, world frame].
  const Eigen::Vector3d& advance(double dt_s);
  const Eigen::Vector3d& value_W_mps() const { return value_; }

 private:
  ControlNoiseParams params_;
  std::mt19937_64 rng_;
  Eigen::Vector3d value_ = Eigen::Vector3d::Zero();
};

}  // namespace dvpf::sim
