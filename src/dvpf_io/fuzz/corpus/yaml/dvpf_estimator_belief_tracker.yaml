# Default parameters of dvpf_belief_tracker (every key optional; see params.hpp).
node_name: belief_tracker
frame_id: world
heartbeat_hz: 1.0
config_file: ""                 # dvpf_io DVPF config (lattice, dt_s); "" = built-in defaults
model_file: ""                  # DVPF-TRANSITION until a TransitionModel message arrives
nominal_move_probability: 0.6   # nominal model when there is no model file
wait_for_model: false           # true: no belief before a model file or message
publish_estimate: true          # msg::Odometry of the belief mean
tracker:
  observation_cell_fraction: 0.35   # observation sigma in cells
  gate_sigma: 5.0
  prune_threshold: 1.0e-10
  command_timeout_s: 0.5            # older commands count as zero velocity
  max_gap_s: 1.0                    # a longer pose gap restarts the belief
dds:
  vendor: cyclonedds
  domain_id: 0
