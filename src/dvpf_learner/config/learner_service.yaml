# dvpf_learner_service parameters (see include/dvpf/learner/learner_service.hpp).
node_name: dvpf_learner_service
heartbeat_hz: 1.0
dds: {vendor: cyclonedds, domain_id: 0}
# DvpfConfig for "learn transition" (lattice, dt_s, training); empty: built-in defaults.
# Relative paths are relative to this file.
config: ""
# Where results go when a request leaves output_dir empty (relative to the working folder).
output_dir: learner_out
# Which learned policy's Q the node publishes on dvpf/model/policy_field: dvpf | vanilla.
publish_field: dvpf
# Reward learning (dvpf_learn reward defaults): plain SGD; only moving steps (net speed over
# 1 s >= min_speed_mps, z >= min_altitude_m) are trained on.
reward: {epochs: 20, seed: 1, temperature: 1.0, gamma: 0.9, learning_rate: 0.05,
         min_speed_mps: 0.2, min_altitude_m: 0.3}
evaluate: {seeds: 5, seed: 1, start_noise_m: 0.05}
# Vehicle limits the reward job's speed model stays within (0: none); from_vehicle: the limits
# the vehicle advertises in dvpf/vehicle/status win when a vehicle is on the bus.
vehicle_limits: {max_speed_xy_mps: 0.0, max_speed_z_mps: 0.0, max_yaw_rate_radps: 0.0,
                 max_accel_mps2: 0.0, from_vehicle: true}
