# Default parameters of dvpf_planner (every key optional; see params.hpp).
node_name: planner
frame_id: world
heartbeat_hz: 1.0
mode: dvpf                 # dvpf | vanilla | expert
input: auto                # belief | pose | auto (belief for dvpf/vanilla, pose for expert)
control_rate_hz: 50.0      # at most this many commands per second
demo_file: ""              # expert: write the flown demonstration (CSV) here
field_update: immediate    # immediate | safe_moment | operator: when a checked field flies
field_check:               # what a new policy field must pass before it may fly
  lattice: null            # null: any valid lattice; or {x: [min_m, max_m, bins], y: [...],
                           #   z: [...], yaw_bins: N}: the only lattice a field may have
  require_limits: true     # the field must carry every limit the planner flies with
  require_provenance: true # learner version and >= 1 demonstration (name, steps, digest)
policy:
  temperature: 1.0         # softmax temperature of the DVPF action memberships
  min_direction_l1: 0.001
  vanilla_scaled_speed: 1.0   # 1 = one lattice cell per filter step
  dt_s: 0.0625             # filter step the field was learned with (action scale)
  speed_prior_weight: 1.0  # as the learner's speed model
  fallback_scaled_speed: 1.0  # fields without a speed model (values_per_cell 8)
limits:                    # every command is shaped to these (0 = no limit)
  max_speed_xy_mps: 0.0
  max_speed_z_mps: 0.0
  max_yaw_rate_radps: 0.0
  max_accel_mps2: 0.0
  from_vehicle: true       # use the limits the vehicle advertises in dvpf/vehicle/status
input_gate:                # which belief / pose stream is followed (input_gate.hpp)
  max_stamp_jump_s: 5.0    # a sample stamped further from the stream's latest is refused...
  confirm_after: 8         # ...unless this many in a row agree: then they are the stream
expert:
  plane: horizontal        # horizontal | vertical
  center_m: [-0.1, -0.1, 0.77]
  radius_m: 1.75
  speed_mps: 1.4
  laps: 2
  clockwise: true
  yaw: tangent             # tangent | fixed
  fixed_yaw_rad: 0.0
  climb_speed_mps: 0.5
  position_gain_1ps: 1.5
  lookahead_s: 0.2
  yaw_gain_1ps: 2.0
  max_speed_mps: 2.0
  skip_takeoff: true       # the vehicle is already hovering: start above the centre
  land_at_end: true
dds:
  vendor: cyclonedds
  domain_id: 0
