# Default parameters of dvpf_vehicle_link (every key optional; see params.hpp).
node_name: vehicle_link
frame_id: world
heartbeat_hz: 1.0         # of simulated time; 0 = off
world_file: ""            # dvpf_sim world YAML, relative to this file; "" = empty arena
seed: 1
initial_pose: {x_m: 0.0, y_m: 0.0, z_m: 1.0, yaw_rad: 0.0}
start: hovering           # hovering | takeoff | ground
time_scale: 1.0           # simulated seconds per wall second
step_period_s: 0.002      # vehicle thread period (wall)
rates:
  status_hz: 10.0
  camera_hz: 0.0          # 0 = camera off; 2-10 Hz for perception
limits:
  max_speed_xy_mps: 2.0
  max_speed_z_mps: 1.0
  max_yaw_rate_radps: 2.0
  saturation_bound: 2.0   # over a limit: saturated (counted); beyond 2x the limit: rejected
failsafe:
  hold_after_s: 0.5       # no valid command for this long: hold position
  land_after_s: 3.0       # no valid command for this long: land
  max_command_age_s: 0.5  # a command stamped further than this from the latest pose: refused
  relaunch: operator      # after a failsafe landing: stay down until the operator takes off
                          # and resumes (operator), or fly the next valid command (command)
geofence:                 # the box the vehicle stays in whatever it is commanded
  enabled: true
  # min_m: [-2.5, -2.5, 0.0]   # omit both: the simulated world's arena; the deployment's
  # max_m: [2.5, 2.5, 2.0]     # geofence (env DVPF_GEOFENCE, set by dvpf_launch) wins
  approach_time_s: 0.5    # outward speed at most (distance to the fence) / this
  breach_tolerance_m: 0.05  # beyond a face by more than this: a breach (counted, logged)
operator:                 # operator commands on dvpf/vehicle/operator (dvpf_operator)
  max_height_m: 2.0       # highest take-off height (also kept under the geofence ceiling)
  takeoff_speed_mps: 0.5  # climb speed of a take-off
  max_request_age_s: 2.0  # older requests (or from before this start) are refused as stale
mocap:
  rate_hz: 100.0
  position_noise_std_m: 0.0003
  yaw_noise_std_rad: 0.002
  dropout_probability: 0.005
  dropout_mean_length_samples: 3.0
camera:
  width_px: 160
  height_px: 120
  horizontal_fov_rad: 0.995
  position_m: [0.0, -6.0, 2.6]
  target_m: [0.0, 0.0, 0.6]
  express_in_world: true
dds:
  vendor: cyclonedds
  domain_id: 0
