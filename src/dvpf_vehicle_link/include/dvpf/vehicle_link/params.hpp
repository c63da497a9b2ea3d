// Parameters of the vehicle link node, read from YAML (`--params FILE.yaml`).
//
// Every key is optional (defaults below, also in config/vehicle_link.yaml); unknown keys and
// values of the wrong type are rejected with the key path named. The keys every node has
// (node::CommonParams) are at the top level, as for every node:
//
//   node_name: vehicle_link        # heartbeat node name
//   frame_id: world                # frame of poses (and of clouds when camera.express_in_world)
//   heartbeat_hz: 1.0              # of backend (sim) time; 0 = off
//   use_sim_time: false            # must stay false: the vehicle link is a time source
//   dds: {vendor: cyclonedds, domain_id: 0}   # --dds / --domain-id / DVPF_DDS / DVPF_DOMAIN_ID win
//   world_file: ""                 # dvpf_sim world YAML; relative to the params file; "" = empty
//                                  # arena
//   seed: 1                        # simulator randomness (wind gusts, noise, dropouts)
//   initial_pose: {x_m: 0.0, y_m: 0.0, z_m: 1.0, yaw_rad: 0.0}
//   start: hovering                # hovering (airborne, hold) | takeoff | ground (idle)
//   time_scale: 1.0                # simulated seconds per wall second (> 0)
//   step_period_s: 0.002           # wall period of the vehicle thread's loop
//   rates: {status_hz: 10.0, camera_hz: 0.0}   # 0 = off (heartbeat_hz: top level)
//   limits: {max_speed_xy_mps: 2.0, max_speed_z_mps: 1.0, max_yaw_rate_radps: 2.0,
//            saturation_bound: 2.0}   # over a limit: saturated; beyond bound x limit: rejected
//   failsafe: {hold_after_s: 0.5, land_after_s: 3.0, max_command_age_s: 0.5,
//              relaunch: operator}
//                                  # relaunch: after a failsafe landing the vehicle stays on
//                                  # the ground until the operator takes off and resumes
//                                  # (operator), or the next valid command flies it (command)
//                                  # a command stamped further than max_command_age_s from the
//                                  # latest pose (older: stale, e.g. delivered after a link
//                                  # cut; or newer) is refused; unstamped (0) ones are not
//                                  # checked; 0 turns the check off
//   geofence: {enabled: true, min_m: [x, y, z], max_m: [x, y, z], approach_time_s: 0.5,
//              breach_tolerance_m: 0.05}   # min_m / max_m omitted: the world's arena box;
//                                          # env DVPF_GEOFENCE="x0,y0,z0,x1,y1,z1" wins
//   operator: {max_height_m: 2.0, takeoff_speed_mps: 0.5, max_request_age_s: 2.0}
//                                  # operator commands (operator_gate.hpp); a take-off is also
//                                  # kept under the geofence's ceiling
//   mocap: {rate_hz: 100.0, position_noise_std_m: 0.0003, yaw_noise_std_rad: 0.002,
//           dropout_probability: 0.005, dropout_mean_length_samples: 3.0}
//   camera: {width_px: 160, height_px: 120, horizontal_fov_rad: 0.995,
//            position_m: [0, -6, 2.6], target_m: [0, 0, 0.6], express_in_world: true}
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "dvpf/node/node_support.hpp"
#include "dvpf/sim/mocap.hpp"
#include "dvpf/sim/rgbd_camera.hpp"
#include "dvpf/vehicle_link/command_watchdog.hpp"
#include "dvpf/vehicle_link/geofence.hpp"
#include "dvpf/vehicle_link/operator_gate.hpp"

namespace dvpf::vehicle_link {

enum class StartMode { kHovering, kTakeoff, kGround };

struct VehicleLinkParams {
  /// node_name, frame_id, heartbeat_hz (of backend time), use_sim_time (must be false), dds.
  node::CommonParams common = node::CommonParams::named("vehicle_link");
  std::filesystem::path world_file;  ///< empty: the default empty arena
  std::uint64_t seed = 1;
  double initial_x_m = 0.0;
  double initial_y_m = 0.0;
  double initial_z_m = 1.0;
  double initial_yaw_rad = 0.0;
  StartMode start = StartMode::kHovering;
  double time_scale = 1.0;
  double step_period_s = 0.002;
  double status_rate_hz = 10.0;
  double camera_rate_hz = 0.0;
  WatchdogParams watchdog;
  /// See the schema above (failsafe.max_command_age_s). >= 0; 0: off.
  double max_command_age_s = 0.5;
  GeofenceParams geofence;
  /// True until min_m / max_m are given (YAML or DVPF_GEOFENCE): the box is then the
  /// simulated world's arena (set by the executable once the world is loaded).
  bool geofence_from_arena = true;
  OperatorParams operator_commands;
  sim::MocapParams mocap;
  sim::RgbdCameraParams camera = default_camera();

  /// Throws std::invalid_argument (or node::ParamsError for the common keys) naming the field
  /// for an out-of-range value.
  void validate() const;
  static sim::RgbdCameraParams default_camera();
};

/// Error in a parameter file: "<source>: <key path>: <problem>" (the one of every node).
using node::ParamsError;

/// Parses YAML text over `base` (only the keys present change) and validates the result.
/// `source` names the input in errors; a relative world_file is resolved against
/// `base_dir`. Throws ParamsError.
VehicleLinkParams parse_params(std::string_view yaml, const std::string& source,
                               const std::filesystem::path& base_dir, VehicleLinkParams base = {});
/// Reads a file (relative world_file resolved against its folder). Throws ParamsError.
VehicleLinkParams load_params(const std::filesystem::path& path, VehicleLinkParams base = {});

/// Parses DVPF_GEOFENCE's form "x0,y0,z0,x1,y1,z1" (min then max, metres) into `params`
/// (geofence box given, no longer from the arena). Throws ParamsError naming `source` and the
/// problem (not six finite numbers, or not min < max on each axis).
void apply_geofence_box(std::string_view text, const std::string& source,
                        VehicleLinkParams& params);

/// The parameters as YAML in the schema above.
std::string to_yaml(const VehicleLinkParams& params);

}  // namespace dvpf::vehicle_link
