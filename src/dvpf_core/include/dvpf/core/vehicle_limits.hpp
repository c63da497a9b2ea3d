// What a vehicle can fly, and the one rule that shapes a velocity command to it (shared by the
// planner, which shapes every command, and the reward learner, which fits its speed model on
// shaped demonstrations so the learned field never asks for more than the vehicle can do).
//
// Rule (documented in docs/ARCHITECTURE.md, "Vehicle limits"):
//   1. translation (vx, vy, vz) is scaled by k = min(1, max_xy / |(vx, vy)|, max_z / |vz|), so
//      its DIRECTION is kept and the tighter of the horizontal and vertical limits decides;
//   2. the yaw rate is clamped to [-max_yaw, max_yaw] on its own (heading and translation are
//      independent axes of the DVPF action);
//   3. with an acceleration limit and a previous command, the change of the translation
//      velocity is scaled to at most max_accel * dt (the result stays inside the speed limits:
//      it lies between two commands that do).
// A limit of 0 means "no such limit". Commands within a relative 1e-9 of a limit are at it.
#pragma once

#include "dvpf/core/lattice.hpp"

namespace dvpf::core {

struct VehicleLimits {
  double max_speed_xy_mps = 0.0;    ///< on sqrt(vx^2 + vy^2); 0: none
  double max_speed_z_mps = 0.0;     ///< on |vz|; 0: none
  double max_yaw_rate_radps = 0.0;  ///< on |yaw rate|; 0: none
  double max_accel_mps2 = 0.0;      ///< on |d(vx, vy, vz)/dt| between commands; 0: none

  /// True when at least one limit is set.
  bool any() const;
  /// Throws std::invalid_argument naming the field when a value is negative or not finite.
  void validate() const;
  bool operator==(const VehicleLimits&) const = default;
};

/// A shaped command and which parts of the rule changed it.
struct ShapedCommand {
  Velocity4 velocity = Velocity4::Zero();
  bool translation_scaled = false;  ///< rule 1
  bool yaw_clamped = false;         ///< rule 2
  bool accel_limited = false;       ///< rule 3
  bool shaped() const { return translation_scaled || yaw_clamped || accel_limited; }
};

/// Rules 1 and 2. A non-finite command is returned unchanged (callers reject those).
ShapedCommand shape_to_limits(const Velocity4& v, const VehicleLimits& limits);
/// Rules 1, 2 and 3 (3 only when max_accel_mps2 > 0 and dt_s > 0): `previous` is the last
/// command sent, `dt_s` the time since it.
ShapedCommand shape_to_limits(const Velocity4& v, const VehicleLimits& limits,
                              const Velocity4& previous, double dt_s);

/// True when `v` is over a speed or yaw-rate limit (beyond the 1e-9 relative tolerance).
bool exceeds_limits(const Velocity4& v, const VehicleLimits& limits);

}  // namespace dvpf::core
