// The geofence of the vehicle link: an axis-aligned box the vehicle stays in whatever it is
// commanded (a planner's field that keeps its edge action off the lattice, a rogue sender, an
// operator's typo). Pure logic: no clock, no middleware; the caller passes the vehicle's
// latest position with every velocity set point.
//
// Rule, per axis and side, with d the distance from the position to that face of the box
// (positive inside, negative beyond it) and tau = approach_time_s:
//   the velocity component towards the face is at most d / tau.
// So far from a face nothing changes; approaching it the vehicle slows in proportion to the
// distance left (it reaches the face asymptotically and holds there: "hold at the fence");
// on the face the outward component is 0; beyond it (an overshoot, a start outside, a gust)
// the component is forced inwards at |d| / tau, back to the face. Motion along a face and
// away from it, and the yaw rate, are never changed. Every set point the rule changes counts
// as a limited step; a run of limited steps is one fence event; entering the region more than
// breach_tolerance_m beyond a face is one breach.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "dvpf/vehicle_link/command_watchdog.hpp"

namespace dvpf::vehicle_link {

struct GeofenceParams {
  /// false: commands pass unchanged (nothing counted).
  bool enabled = true;
  /// The box, world frame, metres: min_m[i] < max_m[i].
  std::array<double, 3> min_m = {-2.5, -2.5, 0.0};
  std::array<double, 3> max_m = {2.5, 2.5, 2.0};
  /// Outward speed allowed per metre of distance left, inverted: > 0 seconds.
  double approach_time_s = 0.5;
  /// Beyond a face by more than this counts as a breach (>= 0).
  double breach_tolerance_m = 0.05;

  /// Throws std::invalid_argument naming the field (geofence.min_m, ...) and the value.
  void validate() const;
  /// "[x0, y0, z0] .. [x1, y1, z1] m, approach 0.5 s".
  std::string describe() const;
};

class Geofence {
 public:
  /// Validates `params` (throws std::invalid_argument).
  explicit Geofence(GeofenceParams params);

  /// `command` shaped by the rule at `position` (x, y, z in metres); counts what it changed.
  /// A non-finite position leaves the command unchanged (the watchdog and the backend deal
  /// with a lost pose; nothing is invented here).
  Command apply(const Command& command, const std::array<double, 3>& position);

  /// True when `position` lies inside the box or on it (within breach_tolerance_m).
  bool contains(const std::array<double, 3>& position) const;

  const GeofenceParams& params() const { return params_; }
  /// Set points the rule changed.
  std::uint64_t limited_steps() const { return limited_steps_; }
  /// Runs of consecutive limited set points (each the vehicle meeting the fence once).
  std::uint64_t events() const { return events_; }
  /// Times the vehicle went from inside to beyond the tolerance.
  std::uint64_t breaches() const { return breaches_; }
  /// The last apply() changed the command.
  bool limiting() const { return limiting_; }

 private:
  GeofenceParams params_;
  std::uint64_t limited_steps_ = 0;
  std::uint64_t events_ = 0;
  std::uint64_t breaches_ = 0;
  bool limiting_ = false;
  bool outside_ = false;
};

}  // namespace dvpf::vehicle_link
