# dvpf_vehicle_link parameters for launch/sim_single_host.yaml (schema: params.hpp).
world_file: ""           # empty arena; a dvpf_sim world YAML relative to this file otherwise
initial_pose: {x_m: 0.0, y_m: 0.0, z_m: 1.0, yaw_rad: 0.0}
start: hovering
time_scale: 1.0
heartbeat_hz: 1.0
rates: {status_hz: 10.0, camera_hz: 0.0}
limits: {max_speed_xy_mps: 2.0, max_speed_z_mps: 1.0, max_yaw_rate_radps: 2.0, saturation_bound: 2.0}
failsafe: {hold_after_s: 0.5, land_after_s: 3.0, relaunch: operator}  # after a failsafe landing: the operator takes off and resumes
