// Whole-flight expert for transition learning (issue 10): a flight as a pilot flies it. Take
// off (the controller's own take-off), hover under position hold, transit under position
// hold to the manoeuvre's start, the manoeuvre flown by velocity commands (piecewise-constant
// commands in random directions and speeds, turning back before the arena's edge), transit
// under position hold to the landing spot, hover, land. Outside the manoeuvre the recorded
// command is zero while the position controller moves the vehicle, as in a real flight log
// that records the velocity interface only.
#pragma once

#include <atomic>
#include <cstdint>

#include <Eigen/Core>

#include "dvpf/sim/demonstration.hpp"
#include "dvpf/sim/simulator.hpp"

namespace dvpf::sim {

struct WholeFlightParams {
  /// Seeds the manoeuvre (segment directions, speeds, durations) and the transit targets.
  std::uint64_t seed = 0;
  /// Expert loop rate: rows of the demonstration.
  double rate_hz = 100.0;
  double hover_s = 1.5;
  double transit_speed_mps = 0.5;
  /// Length of the velocity-command manoeuvre.
  double manoeuvre_s = 40.0;
  /// Each command segment lasts uniform [min, max] seconds.
  double segment_min_s = 1.5;
  double segment_max_s = 3.0;
  /// The command ramps (smoothstep) from one segment's to the next over this long.
  double ramp_s = 0.5;
  /// Horizontal command speed uniform [min, max]; vertical components at half of it.
  double min_speed_mps = 0.3;
  double max_speed_mps = 1.2;
  /// A segment also turns with yaw rate uniform +-[0.3, max] with this probability.
  double yaw_probability = 0.3;
  double max_yaw_rate_radps = 1.0;
  /// The manoeuvre keeps to |x|, |y| <= half_extent_m and z in [min_z_m, max_z_m].
  double half_extent_m = 1.6;
  double min_z_m = 0.5;
  double max_z_m = 1.6;

  /// Throws SimError naming the field.
  void validate() const;
};

/// Flies a whole flight with `sim`, which must start resting on the floor in kIdle (the
/// default SimulatorConfig). Stops early and returns what it has when `stop` becomes true.
/// `completed` is true once the vehicle is back on the floor, disarmed.
Demonstration fly_whole_flight(Simulator& sim, const WholeFlightParams& params,
                               const std::atomic<bool>* stop = nullptr);

}  // namespace dvpf::sim
