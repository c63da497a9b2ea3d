# dvpf_vehicle_link for the flights of ./dvpf demo (scripts/demo.sh copies this beside each
# flight's launch file and sets the seed per flight). Every flight starts a fresh simulator
# hovering at the demonstration's start: the centre of the circle, 1 m up.
node_name: vehicle_link
seed: 1
world_file: ""
initial_pose: {x_m: 0.0, y_m: 0.0, z_m: 1.0, yaw_rad: 0.0}
start: hovering
time_scale: 1.0
heartbeat_hz: 2.0
rates: {status_hz: 10.0, camera_hz: 2.0}   # camera for dvpf_perception
limits: {max_speed_xy_mps: 2.0, max_speed_z_mps: 1.0, max_yaw_rate_radps: 2.0, saturation_bound: 2.0}
failsafe: {hold_after_s: 0.5, land_after_s: 3.0}
