// The 8 basis directions of the action space and soft action memberships (beta).
#pragma once

#include <array>
#include <string_view>

#include "dvpf/core/lattice.hpp"

namespace dvpf::core {

inline constexpr int kNumActions = 8;

/// Basis directions in this order: +x, -x, +y, -y, +z, -z, +yaw, -yaw.
enum class Action : int { kPosX = 0, kNegX, kPosY, kNegY, kPosZ, kNegZ, kPosYaw, kNegYaw };

inline constexpr std::array<std::string_view, kNumActions> kActionNames = {
    "+x", "-x", "+y", "-y", "+z", "-z", "+yaw", "-yaw"};

/// The axis (0..3) and sign (+1/-1) of basis direction j.
inline constexpr int action_axis(int j) { return j / 2; }
inline constexpr int action_sign(int j) { return (j % 2 == 0) ? 1 : -1; }

/// Soft memberships of an action over the basis: beta_j >= 0, sum_j beta_j = 1.
using Beta = std::array<double, kNumActions>;

/// Nominal speeds that make the four velocity components comparable before the L1 norm.
/// A component is divided by its nominal speed (m/s for x, y, z; rad/s for yaw).
struct ActionScale {
  double vx_mps = 1.0;
  double vy_mps = 1.0;
  double vz_mps = 1.0;
  double yaw_rate_radps = 1.0;

  /// Nominal speed of one cell per step on every axis: cell(a) / dt_s. With it, unit scaled
  /// speed means "one lattice cell per filter step" on every axis.
  static ActionScale from_lattice(const Lattice& lattice, double dt_s);
  double axis(int a) const;
};

/// Maps velocities to basis memberships and back.
///
/// beta_j = max(0, a_s . e_j) / |a_s|_1 with a_s the velocity divided per axis by the nominal
/// speeds. Zero and tiny actions (|a_s|_1 < kTinyL1) have no direction: they map to the uniform
/// mix beta_j = 1/8 (whose expected motion is the mean of all kernels), never to NaN.
class ActionBasis {
 public:
  static constexpr double kTinyL1 = 1e-9;

  /// Throws std::invalid_argument when a nominal speed is not finite and positive.
  explicit ActionBasis(const ActionScale& scale);

  const ActionScale& scale() const { return scale_; }

  /// Throws std::invalid_argument on a non-finite velocity component.
  Beta beta(const Velocity4& velocity) const;
  /// |a_s|_1 of the scaled velocity.
  double scaled_l1(const Velocity4& velocity) const;
  /// Velocity whose memberships are beta and whose scaled L1 norm is scaled_l1:
  /// v = scaled_l1 * sum_j beta_j e_j, then multiplied back by the nominal speeds.
  Velocity4 velocity(const Beta& beta, double scaled_l1) const;
  /// Index of the largest beta_j (lowest index on ties).
  static int dominant(const Beta& beta);
  /// The uniform mix.
  static Beta uniform();

 private:
  ActionScale scale_;
};

}  // namespace dvpf::core
